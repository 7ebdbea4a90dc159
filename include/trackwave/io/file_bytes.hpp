// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
/// A file's bytes: reading them whole or in chunks, their SHA-256 (the identity of an ingested
/// file), and checking and decoding them as text. No knowledge of tables or profiles.
#include <cstddef>
#include <fstream>
#include <memory>
#include <string>
#include <string_view>

struct evp_md_ctx_st;  // OpenSSL's EVP_MD_CTX

namespace trackwave::io {

/// The size of the chunks a file is streamed in [bytes].
inline constexpr std::size_t kReadChunkBytes = 1u << 20;

/// Whole file contents; throws InputError if it cannot be opened or is a directory.
std::string ReadFileBytes(const std::string& path);

/// The file opened for binary reading at its start, and its size [bytes] in `size`. Throws
/// InputError if it cannot be opened or read.
std::ifstream OpenForReading(const std::string& path, std::size_t& size);

/// SHA-256 fed piece by piece (OpenSSL's EVP interface, every return value checked). Errors
/// (InputError) name `path`, which must outlive the stream.
class Sha256Stream {
 public:
  explicit Sha256Stream(const std::string& path);
  ~Sha256Stream();
  Sha256Stream(const Sha256Stream&) = delete;
  Sha256Stream& operator=(const Sha256Stream&) = delete;
  void Update(const char* data, std::size_t n);
  /// The hex digest; `size` is the file's size when it was opened: a file that changed size
  /// while it was read is refused.
  std::string Finish(std::size_t size);
  std::size_t bytes() const { return bytes_; }

 private:
  struct Free {
    void operator()(evp_md_ctx_st* c) const;
  };
  const std::string& path_;
  std::unique_ptr<evp_md_ctx_st, Free> ctx_;
  std::size_t bytes_ = 0;
};

/// Hex SHA-256 of a file, streamed.
std::string Sha256File(const std::string& path);

/// Hex SHA-256 of the bytes: the identity of an ingested file.
std::string Sha256Hex(const std::string& bytes);

/// Converts text in `encoding` (utf-8, gbk, gb18030) to UTF-8. Throws InputError on bytes that
/// are not valid in that encoding, naming their byte offset in the file (`bytes` starting at
/// file offset `file_offset`).
std::string DecodeToUtf8(std::string_view bytes, const std::string& encoding, const std::string& origin,
                         std::size_t file_offset = 0);

/// Refuses bytes that are not text in `encoding`: a NUL byte, a gzip or UTF-16 file, bytes
/// invalid in UTF-8 (for "utf-8"; DecodeToUtf8 checks the other encodings). Throws InputError
/// naming the byte offset in the file (`bytes` starting at file offset `file_offset`).
void CheckText(std::string_view bytes, const std::string& encoding, const std::string& origin,
               std::size_t file_offset = 0);

}  // namespace trackwave::io
