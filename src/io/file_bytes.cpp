// SPDX-License-Identifier: GPL-3.0-or-later
#include "trackwave/io/file_bytes.hpp"

#include <fmt/format.h>
#include <iconv.h>
#include <openssl/evp.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>

#include "trackwave/core/error.hpp"

namespace trackwave::io {

namespace {

// Offset of the first byte that is not part of valid UTF-8 (RFC 3629: no overlong forms, no
// surrogates, nothing above U+10FFFF), or npos. ASCII runs are skipped eight bytes at a time.
std::size_t InvalidUtf8Offset(std::string_view s) {
  const auto* b = reinterpret_cast<const unsigned char*>(s.data());
  const std::size_t n = s.size();
  std::size_t i = 0;
  while (i < n) {
    if (i + 8 <= n) {
      std::uint64_t w;
      std::memcpy(&w, b + i, 8);
      if ((w & 0x8080808080808080ull) == 0) {
        i += 8;
        continue;
      }
    }
    const unsigned char c = b[i];
    if (c < 0x80) {
      ++i;
      continue;
    }
    std::size_t len;
    unsigned char lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c >= 0xC2 && c <= 0xDF) len = 2;
    else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i;
    }
    if (i + len > n) return i;
    if (b[i + 1] < lo || b[i + 1] > hi) return i;
    for (std::size_t k = 2; k < len; ++k)
      if ((b[i + k] & 0xC0) != 0x80) return i;
    i += len;
  }
  return std::string_view::npos;
}


// Owner of the iconv handle: released on every path, exceptions included.
class IconvHandle {
 public:
  explicit IconvHandle(iconv_t cd) : cd_(cd) {}
  ~IconvHandle() {
    if (*this) iconv_close(cd_);
  }
  IconvHandle(const IconvHandle&) = delete;
  IconvHandle& operator=(const IconvHandle&) = delete;
  explicit operator bool() const { return cd_ != reinterpret_cast<iconv_t>(-1); }
  iconv_t get() const { return cd_; }

 private:
  iconv_t cd_;
};

std::string HexDigest(const unsigned char* digest, unsigned int len) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex(2 * len, '0');
  for (unsigned i = 0; i < len; ++i) {
    hex[2 * i] = kHex[digest[i] >> 4];
    hex[2 * i + 1] = kHex[digest[i] & 0xF];
  }
  return hex;
}

}  // namespace

std::string ReadFileBytes(const std::string& path) {
  // A directory opens as a stream on Linux and "has" a size near 2^63: said, not an allocation error.
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError(fmt::format("{}: a directory: expected a file", path));
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  const auto size = static_cast<std::streamoff>(in.tellg());
  if (size < 0) throw InputError(fmt::format("{}: cannot read (not a regular file?)", path));
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.seekg(0);
  if (!in.read(bytes.data(), size)) throw InputError(fmt::format("{}: read failed: {}", path, std::strerror(errno)));
  return bytes;
}

std::ifstream OpenForReading(const std::string& path, std::size_t& size) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw InputError(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  const auto end = static_cast<std::streamoff>(in.tellg());
  if (end < 0) throw InputError(fmt::format("{}: cannot read (not a regular file?)", path));
  size = static_cast<std::size_t>(end);
  in.seekg(0);
  return in;
}

Sha256Stream::Sha256Stream(const std::string& path) : path_(path), ctx_(EVP_MD_CTX_new()) {
  if (!ctx_ || EVP_DigestInit_ex(ctx_.get(), EVP_sha256(), nullptr) != 1)
    throw InputError(fmt::format("{}: SHA-256 cannot start (OpenSSL)", path_));
}

Sha256Stream::~Sha256Stream() = default;

void Sha256Stream::Free::operator()(evp_md_ctx_st* c) const { EVP_MD_CTX_free(c); }

void Sha256Stream::Update(const char* data, std::size_t n) {
  if (EVP_DigestUpdate(ctx_.get(), data, n) != 1) throw InputError(fmt::format("{}: SHA-256 failed (OpenSSL)", path_));
  bytes_ += n;
}

std::string Sha256Stream::Finish(std::size_t size) {
  if (bytes_ != size)
    throw InputError(fmt::format("{}: read {} bytes of {}: the file changed while it was read", path_, bytes_, size));
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_DigestFinal_ex(ctx_.get(), digest, &len) != 1 || len != 32)
    throw InputError(fmt::format("{}: SHA-256 failed (OpenSSL)", path_));
  return HexDigest(digest, len);
}

std::string Sha256File(const std::string& path) {
  std::size_t size = 0;
  std::ifstream in = OpenForReading(path, size);
  Sha256Stream hash(path);
  std::string buffer(kReadChunkBytes, '\0');
  while (in) {
    in.read(buffer.data(), static_cast<std::streamsize>(buffer.size()));
    if (in.bad())
      throw InputError(fmt::format("{}: read failed after {} bytes: {}", path, hash.bytes(), std::strerror(errno)));
    hash.Update(buffer.data(), static_cast<std::size_t>(in.gcount()));
  }
  return hash.Finish(size);
}

std::string Sha256Hex(const std::string& bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int len = 0;
  if (EVP_Digest(bytes.data(), bytes.size(), digest, &len, EVP_sha256(), nullptr) != 1 || len != 32)
    throw InputError("SHA-256 failed (OpenSSL)");
  return HexDigest(digest, len);
}


std::string DecodeToUtf8(std::string_view bytes, const std::string& encoding, const std::string& origin,
                         std::size_t file_offset) {
  std::string from = encoding == "gbk" ? "GBK" : encoding == "gb18030" ? "GB18030" : encoding;
  IconvHandle cd(iconv_open("UTF-8", from.c_str()));
  if (!cd) throw ConfigError(fmt::format("{}: text encoding \"{}\" is not supported here", origin, encoding));
  std::string out(bytes.size() * 2 + 16, '\0');
  char* in_ptr = const_cast<char*>(bytes.data());
  std::size_t in_left = bytes.size();
  char* out_ptr = out.data();
  std::size_t out_left = out.size();
  while (in_left > 0) {
    if (iconv(cd.get(), &in_ptr, &in_left, &out_ptr, &out_left) == static_cast<std::size_t>(-1)) {
      if (errno == E2BIG) {
        std::size_t used = out.size() - out_left;
        out.resize(out.size() * 2);
        out_ptr = out.data() + used;
        out_left = out.size() - used;
        continue;
      }
      const std::size_t offset = bytes.size() - in_left;
      throw InputError(fmt::format("{}: byte offset {}: bytes 0x{:02x}... are not valid {} text", origin,
                                   file_offset + offset, static_cast<unsigned char>(bytes[offset]), encoding));
    }
  }
  out.resize(out.size() - out_left);
  return out;
}

void CheckText(std::string_view bytes, const std::string& encoding, const std::string& origin,
               std::size_t file_offset) {
  const auto* u = reinterpret_cast<const unsigned char*>(bytes.data());
  if (file_offset == 0 && bytes.size() >= 2) {
    if (u[0] == 0x1F && u[1] == 0x8B)
      throw InputError(fmt::format("{}: byte offset 0: a gzip-compressed file, not text: decompress it first", origin));
    if ((u[0] == 0xFF && u[1] == 0xFE) || (u[0] == 0xFE && u[1] == 0xFF))
      throw InputError(fmt::format("{}: byte offset 0: UTF-16 text (byte-order mark 0x{:02x} 0x{:02x}): convert it "
                                   "to UTF-8", origin, u[0], u[1]));
  }
  if (const void* nul = std::memchr(bytes.data(), '\0', bytes.size())) {
    const auto at = static_cast<std::size_t>(static_cast<const char*>(nul) - bytes.data());
    throw InputError(fmt::format("{}: byte offset {}: a NUL byte: expected {} text (binary data, or UTF-16 without a "
                                 "byte-order mark?)", origin, file_offset + at, encoding));
  }
  if (encoding != "utf-8") return;  // GBK/GB18030: DecodeToUtf8 checks the bytes
  const std::size_t bad = InvalidUtf8Offset(bytes);
  if (bad != std::string_view::npos)
    throw InputError(fmt::format("{}: byte offset {}: byte 0x{:02x} is not valid UTF-8 text (for another encoding, "
                                 "use a profile with text.encoding, e.g. --profile cn-inspection-gbk)",
                                 origin, file_offset + bad, u[bad]));
}

}  // namespace trackwave::io
