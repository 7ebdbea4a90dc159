// SPDX-License-Identifier: GPL-3.0-or-later
// Parameter files: strict keys, zero where physical, the effective values, the two vehicles.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "../vtsdm/sample_vehicle.hpp"
#include "trackwave/core/error.hpp"
#include "trackwave/core/names.hpp"
#include "trackwave/io/reader.hpp"
#include "trackwave/params/parameter_files.hpp"
#include "trackwave/vtsdm/modal.hpp"
#include "trackwave/vtsdm/thresholds.hpp"

namespace trackwave::params {
namespace {

using vtsdm::testing::Crh380Text;

std::string Replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  EXPECT_NE(pos, std::string::npos) << from;
  if (pos != std::string::npos) text.replace(pos, from.size(), to);
  return text;
}

template <class F>
std::string ErrorOf(F&& parse) {
  try {
    parse();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ConfigError";
  return {};
}

double Frequency(const std::vector<vtsdm::Mode>& modes, const std::string& label, double* damping = nullptr) {
  for (const auto& m : modes)
    if (m.label == label) {
      if (damping) *damping = m.damping_ratio;
      return m.frequency_hz;
    }
  ADD_FAILURE() << "no mode " << label;
  return 0;
}

TEST(Names, NearestByEditDistance) {
  EXPECT_EQ(EditDistance("kitten", "sitting"), 3u);
  EXPECT_EQ(NearestName("equivalent_conicty", {"half_spacing_m", "equivalent_conicity", "rail_crown_radius_m"}),
            "equivalent_conicity");
}

TEST(ParameterFiles, MisspeltVehicleKeyIsAnErrorNamingFileKeyAndNearest) {
  // The case: a misspelt conicity ran with exit 0 on the default.
  const auto text = Replace(Crh380Text(), "half_spacing_m = 0.7465", "half_spacing_m = 0.7465\nequivalent_conicty = 0.2");
  const auto msg = ErrorOf([&] { ParseVehicleToml(text, "v.toml"); });
  EXPECT_NE(msg.find("v.toml: line "), std::string::npos) << msg;
  EXPECT_NE(msg.find("unknown key \"equivalent_conicty\" in [contact]"), std::string::npos) << msg;
  EXPECT_NE(msg.find("nearest valid key: \"equivalent_conicity\""), std::string::npos) << msg;
  // An unknown table, and an unknown top-level key.
  EXPECT_NE(ErrorOf([&] { ParseVehicleToml(Replace(Crh380Text(), "[bogie]", "[bogy]"), "v.toml"); })
                .find("unknown table [bogy] (nearest valid table: [bogie])"),
            std::string::npos);
  EXPECT_NE(ErrorOf([&] { ParseVehicleToml("nmae = \"x\"\n" + Crh380Text(), "v.toml"); }).find("nearest valid key: \"name\""),
            std::string::npos);
}

TEST(ParameterFiles, MisspeltTrackKeyIsAnError) {
  // The case: `stifness_mn_per_m = 32.5` silently fell back to 60 MN/m.
  const auto msg = ErrorOf([] { ParseTrackToml("[fastener]\nstifness_mn_per_m = 32.5\n", "t.toml"); });
  EXPECT_NE(msg.find("t.toml: line 2: unknown key \"stifness_mn_per_m\" in [fastener] (nearest valid key: "
                     "\"stiffness_mn_per_m\")"),
            std::string::npos)
      << msg;
  // Spelt right, the value is used: the static deflection grows as the pads soften.
  const auto soft = ParseTrackToml("[fastener]\nstiffness_mn_per_m = 32.5\n", "t.toml");
  EXPECT_DOUBLE_EQ(soft.fastener_stiffness_n_per_m, 32.5e6);
  EXPECT_GT(vtsdm::StaticRailDeflection(soft, 70e3, 0), vtsdm::StaticRailDeflection(vtsdm::TrackParameters{}, 70e3, 0));
  EXPECT_NE(ErrorOf([] { ParseTrackToml("[mesh]\nwindow_slabs = 7.5\n", "t.toml"); }).find("expected an integer"),
            std::string::npos);
}

// Issue 11: keys of the other track type say the file's type, the thing to change.
TEST(ParameterFiles, KeysOfTheOtherTrackTypeSayTheFilesType) {
  std::string msg = ErrorOf([] { ParseTrackToml("type = \"ballasted\"\n[slab]\nfasteners = 4\n", "b.toml"); });
  EXPECT_NE(msg.find("b.toml: line 2: table [slab] belongs to a slab track file, but this file's type is "
                     "\"ballasted\": set type = \"slab\""),
            std::string::npos)
      << msg;
  msg = ErrorOf([] { ParseTrackToml("type = \"ballasted\"\n[mesh]\nwindow_slabs = 4\n", "b.toml"); });
  EXPECT_NE(msg.find("line 3: [mesh] window_slabs belongs to a slab track file"), std::string::npos) << msg;
  msg = ErrorOf([] { ParseTrackToml("[ballast]\nmass_kg = 1\n", "s.toml"); });
  EXPECT_NE(msg.find("table [ballast] belongs to a ballasted track file, but this file's type is \"slab\" (the "
                     "default: the file has no type key): set type = \"ballasted\""),
            std::string::npos)
      << msg;
  // Unknown to both types: still the nearest valid key.
  msg = ErrorOf([] { ParseTrackToml("type = \"ballasted\"\n[ballast]\nmas_kg = 1\n", "b.toml"); });
  EXPECT_NE(msg.find("mass_kg"), std::string::npos) << msg;
}

TEST(ParameterFiles, ZeroAcceptedWhereAbsentIsPhysicalRefusedWhereSingular) {
  // Accepted: springs and dampers a vehicle can lack.
  for (const auto& [from, to] : std::vector<std::pair<std::string, std::string>>{
           {"longitudinal_stiffness_mn_per_m = 9.0", "longitudinal_stiffness_mn_per_m = 0"},
           {"longitudinal_stiffness_mn_per_m = 0.24", "longitudinal_stiffness_mn_per_m = 0"},
           {"yaw_damper_kns_per_m = 250.0", "yaw_damper_kns_per_m = 0"},
           {"anti_roll_mnm_per_rad = 2.5", "anti_roll_mnm_per_rad = 0"},
           {"vertical_damping_kns_per_m = 5.0", "vertical_damping_kns_per_m = 0"}})
    EXPECT_NO_THROW(ParseVehicleToml(Replace(Crh380Text(), from, to), "v.toml")) << to;
  // Refused, saying why.
  auto msg = ErrorOf([] {
    ParseVehicleToml(Replace(Crh380Text(), "vertical_stiffness_mn_per_m = 1.04", "vertical_stiffness_mn_per_m = 0"), "v.toml");
  });
  EXPECT_NE(msg.find("primary.vertical_stiffness_mn_per_m = 0: expected a positive number (the bogies would have no "
                     "vertical support"),
            std::string::npos)
      << msg;
  msg = ErrorOf([] { ParseVehicleToml(Replace(Crh380Text(), "mass_kg = 3200", "mass_kg = 0"), "v.toml"); });
  EXPECT_NE(msg.find("mass matrix singular"), std::string::npos) << msg;
  msg = ErrorOf([] { ParseTrackToml("[fastener]\nstiffness_mn_per_m = 0\n", "t.toml"); });
  EXPECT_NE(msg.find("fastener.stiffness_mn_per_m = 0"), std::string::npos) << msg;
  EXPECT_NO_THROW(ParseTrackToml("[fastener]\ndamping_kns_per_m = 0\n", "t.toml"));
}

TEST(ParameterFiles, LongitudinalElementsInPitchIsAChoice) {
  // The figures: bogie pitch 5.89 Hz with the longitudinal springs acting in pitch and
  // about 4.9 without; carbody pitch damping 0.152 with the yaw dampers' share and 0.048
  // without. Tolerances: the last printed digit.
  const auto with = vtsdm::ModalAnalysis(vtsdm::AssembledVehicle(ParseVehicleToml(Crh380Text(), "v.toml")));
  const auto without = vtsdm::ModalAnalysis(vtsdm::AssembledVehicle(
      ParseVehicleToml(Crh380Text() + "\n[model]\nlongitudinal_elements_in_pitch = false\n", "v.toml")));
  double zeta_with = 0, zeta_without = 0;
  EXPECT_NEAR(Frequency(with, "carbody pitch", &zeta_with), 1.193, 0.001);
  Frequency(without, "carbody pitch", &zeta_without);
  EXPECT_NEAR(zeta_with, 0.152, 0.001);
  EXPECT_NEAR(zeta_without, 0.049, 0.001);
  double bogie_with = 0, bogie_without = 0;
  for (const auto& m : with)
    if (m.label.find("pitch") != std::string::npos && m.label.find("bogie") != std::string::npos) bogie_with = m.frequency_hz;
  for (const auto& m : without)
    if (m.label.find("pitch") != std::string::npos && m.label.find("bogie") != std::string::npos)
      bogie_without = m.frequency_hz;
  EXPECT_NEAR(bogie_with, 5.894, 0.005);
  EXPECT_NEAR(bogie_without, 4.92, 0.01);
  // The vertical bounce is not touched by the choice.
  EXPECT_NEAR(Frequency(with, "carbody bounce"), Frequency(without, "carbody bounce"), 1e-9);
}

TEST(ParameterFiles, EffectiveValuesEchoTheFileInItsUnits) {
  const auto v = ParseVehicleToml(Crh380Text(), "v.toml");
  const auto j = EffectiveVehicle(v);
  EXPECT_EQ(j["name"], v.name);
  EXPECT_DOUBLE_EQ(j["primary"]["vertical_stiffness_mn_per_m"].get<double>(), 1.04);
  EXPECT_DOUBLE_EQ(j["secondary"]["yaw_damper_kns_per_m"].get<double>(), 250.0);
  EXPECT_DOUBLE_EQ(j["contact"]["equivalent_conicity"].get<double>(), 0.05);  // the default, echoed
  EXPECT_EQ(j["model"]["longitudinal_elements_in_pitch"], true);
  const auto t = EffectiveTrack(ParseTrackToml("[fastener]\nstiffness_mn_per_m = 32.5\n", "t.toml"));
  EXPECT_DOUBLE_EQ(t["fastener"]["stiffness_mn_per_m"].get<double>(), 32.5);
  EXPECT_DOUBLE_EQ(t["rail"]["vertical_inertia_cm4"].get<double>(), 3217);
  EXPECT_EQ(t["mesh"]["window_slabs"], 7);
}

TEST(ParameterFiles, ManchesterBenchmarkCar) {
  const auto loaded = LoadVehicleFile(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/vehicles/manchester_benchmark.toml");
  const auto& p = loaded.params;
  EXPECT_EQ(loaded.sha256.size(), 64u);
  // Carbody bounce against the closed form: the carbody on the secondary springs in series
  // with the primary ones (bogie mass neglected: within 1 %, the bogie bounce is 7 times higher).
  const double per_bogie = 1 / (1 / (2 * p.secondary.vertical_stiffness_n_per_m) + 1 / (4 * p.primary.vertical_stiffness_n_per_m));
  const double closed = std::sqrt(2 * per_bogie / p.carbody.mass_kg) / (2 * M_PI);
  EXPECT_NEAR(Frequency(vtsdm::ModalAnalysis(vtsdm::AssembledVehicle(p)), "carbody bounce") / closed, 1.0, 0.01);
}

TEST(ParameterFiles, FleetEnvelopeIsTheStricterVehiclePerSpeed) {
  const auto crh = ParseVehicleToml(Crh380Text(), "crh380.toml");
  const auto mb = LoadVehicleFile(std::string(TRACKWAVE_SOURCE_DIR) + "/sample_data/vehicles/manchester_benchmark.toml").params;
  vtsdm::ThresholdOptions o;
  o.protocol = vtsdm::Protocol::kSteady;  // the frequency response: fast and exact for this check
  for (double v : {160.0, 250.0, 350.0}) o.speeds_ms.push_back(v / 3.6);
  for (double l = 20; l <= 200; l += 10) o.wavelengths_m.push_back(l);
  o.amplitudes_m = {1e-3, 2e-3, 3e-3};
  const auto a = vtsdm::ComputeThresholds(crh, o), b = vtsdm::ComputeThresholds(mb, o);
  const auto env = vtsdm::Envelope({a, b});
  ASSERT_EQ(env.size(), 3u);
  for (std::size_t i = 0; i < env.size(); ++i) {
    EXPECT_DOUBLE_EQ(env[i].management_amplitude_m,
                     std::min(a.rows[i].management_amplitude_m, b.rows[i].management_amplitude_m));
    EXPECT_DOUBLE_EQ(env[i].management_amplitude_rounded_m,
                     std::min(a.rows[i].management_amplitude_rounded_m, b.rows[i].management_amplitude_rounded_m));
    EXPECT_DOUBLE_EQ(env[i].sensitive_wavelength_m, std::max(a.rows[i].sensitive_wavelength_m, b.rows[i].sensitive_wavelength_m));
    // The benchmark car's carbody (1.07 Hz, more damped) responds less than the CRH380's
    // (0.92 Hz) at these speeds, and its sensitive wavelength is shorter (lambda_s = v / f0):
    // the CRH380 governs the fleet table.
    EXPECT_LT(b.rows[i].sensitive_wavelength_m, a.rows[i].sensitive_wavelength_m);
    EXPECT_GT(b.rows[i].management_amplitude_m, a.rows[i].management_amplitude_m);
  }
  // The envelope does not depend on the order of the vehicles.
  const auto reversed = vtsdm::Envelope({b, a});
  for (std::size_t i = 0; i < env.size(); ++i) {
    EXPECT_DOUBLE_EQ(reversed[i].management_amplitude_m, env[i].management_amplitude_m);
    EXPECT_DOUBLE_EQ(reversed[i].sensitive_wavelength_m, env[i].sensitive_wavelength_m);
  }
}

}  // namespace
}  // namespace trackwave::params
