#include "sim/config.hpp"

#include <gtest/gtest.h>

#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "common/error.hpp"
#include "common/file.hpp"

using namespace pinpoint;

namespace {
std::string error_of(const std::string& text) {
  try {
    parse_config(text, "cfg.toml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(Config, DefaultsAreTheSpecValues) {
  const Config c;
  EXPECT_EQ(c.vehicle.wet_mass_kg, 1500);
  EXPECT_EQ(c.vehicle.dry_mass_kg, 1000);
  EXPECT_EQ(c.vehicle.isp_s, 225);
  EXPECT_EQ(c.vehicle.g0_mps2, 9.80665);
  EXPECT_EQ(c.vehicle.tmax_n, 6000);
  EXPECT_EQ(c.world.gravity_mps2, 1.62);
  EXPECT_EQ(c.episode.dt_s, 0.2);
  EXPECT_EQ(c.initial.r_min_m, Vec3(1500, -250, 2200));
  EXPECT_EQ(c.initial.v_max_mps, Vec3(-80, 30, -20));
  EXPECT_EQ(c.reward.alpha, -0.01);
  EXPECT_EQ(c.reward.kappa, 10);
  EXPECT_EQ(c.target.v_mps, Vec3(0, 0, -1));
  EXPECT_NO_THROW(validate_config(c, "defaults"));
}

TEST(Config, RoundTripsExactly) {
  Config c;
  c.vehicle.isp_s = 311.123456789;
  c.initial.r_min_m = Vec3(0.1, -1.0 / 3.0, 2000);
  c.episode.rk4_substeps = 7;
  c.episode.terminate_on_violation = false;
  const Config d = parse_config(to_toml(c), "round-trip");
  EXPECT_EQ(to_toml(d), to_toml(c));
  EXPECT_EQ(d.vehicle.isp_s, c.vehicle.isp_s);
  EXPECT_EQ(d.initial.r_min_m, c.initial.r_min_m);
  EXPECT_EQ(d.episode.rk4_substeps, 7);
  EXPECT_FALSE(d.episode.terminate_on_violation);
}

TEST(Config, PartialFileOverridesDefaults) {
  const Config c = parse_config("[vehicle]\nisp_s = 300\n[world]\ngravity_mps2 = 1.6\n", "cfg.toml");
  EXPECT_EQ(c.vehicle.isp_s, 300);
  EXPECT_EQ(c.world.gravity_mps2, 1.6);
  EXPECT_EQ(c.vehicle.tmax_n, 6000);
}

TEST(Config, UnknownKeyNamesFileLineAndKey) {
  const std::string e = error_of("[vehicle]\nisp_s = 300\nisp_sec = 3\n");
  EXPECT_NE(e.find("cfg.toml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("vehicle.isp_sec"), std::string::npos) << e;
}

TEST(Config, TrainSectionBelongsToTheTrainer) {
  // The trainer's [train] table may share the file; the simulator passes over it.
  const Config c = parse_config("[vehicle]\nisp_s = 300\n[train]\nanything = 1\n", "cfg.toml");
  EXPECT_EQ(c.vehicle.isp_s, 300);
  EXPECT_TRUE(is_foreign_config_section("train"));
  EXPECT_FALSE(is_foreign_config_section("vehicle"));
}

TEST(Config, UnknownSection) {
  EXPECT_NE(error_of("[vehicel]\nisp_s = 3\n").find("unknown configuration section 'vehicel'"), std::string::npos);
}

TEST(Config, OutOfRangeNamesFieldAndValue) {
  const std::string e = error_of("[vehicle]\nisp_s = -5\n");
  EXPECT_NE(e.find("vehicle.isp_s"), std::string::npos) << e;
  EXPECT_NE(e.find("-5"), std::string::npos) << e;
  EXPECT_NE(error_of("[vehicle]\nwet_mass_kg = -1500\n").find("vehicle.wet_mass_kg"), std::string::npos);
}

TEST(Config, WrongTypes) {
  EXPECT_NE(error_of("[vehicle]\nisp_s = \"fast\"\n").find("must be a number"), std::string::npos);
  EXPECT_NE(error_of("[episode]\nrk4_substeps = 2.5\n").find("must be an integer"), std::string::npos);
  EXPECT_NE(error_of("[initial]\nr_min_m = [1, 2]\n").find("array of 3"), std::string::npos);
  EXPECT_NE(error_of("[episode]\nterminate_on_violation = 1\n").find("true or false"), std::string::npos);
}

TEST(Config, SyntaxErrorHasLine) {
  const std::string e = error_of("[vehicle]\nisp_s = = 3\n");
  EXPECT_NE(e.find("cfg.toml:2"), std::string::npos) << e;
}

TEST(Config, InconsistentFields) {
  EXPECT_NE(error_of("[vehicle]\ndry_mass_kg = 1500\n").find("vehicle.dry_mass_kg"), std::string::npos);
  EXPECT_NE(error_of("[vehicle]\ntmin_n = 7000\n").find("vehicle.tmin_n"), std::string::npos);
  EXPECT_NE(error_of("[initial]\nr_min_m = [2500, 0, 2200]\n").find("initial.r_min_m"), std::string::npos);
  EXPECT_NE(error_of("[camera]\nfocal_mm = 1.0\n").find("camera.focal_mm"), std::string::npos);
}

TEST(Config, MissingFile) {
  try {
    load_config("/nonexistent/x.toml");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/x.toml"), std::string::npos);
  }
}

// The table writes what it always wrote: a recorded run's config.toml comes back byte for
// byte, apart from the keys added since it was recorded (camera.photometry and the [nav]
// table, the last one), which appear at their defaults.
TEST(Config, RecordedRunConfigIsWrittenBackByteForByte) {
  const std::string path = std::string(PINPOINT_SOURCE_DIR) + "/docs/results/runs/image_privileged/config.toml";
  const std::string text = read_file(path, "the recorded configuration");
  std::string out = to_toml(parse_config(text, path));
  const size_t nav = out.find("\n[nav]\n");
  ASSERT_NE(nav, std::string::npos);
  out.erase(nav);
  // Keys added since the run was recorded: the altimeter's constant bias.
  const size_t bias = out.find("\nbias_frac = 0.0");
  ASSERT_NE(bias, std::string::npos);
  out.erase(bias + 1, out.find('\n', bias + 1) - bias);
  const size_t ph = out.find("photometry = 'lommel-seeliger'");
  ASSERT_NE(ph, std::string::npos);
  out.erase(ph, out.find('\n', ph) + 1 - ph);
  if (!out.empty() && out.back() != '\n') out += '\n';
  EXPECT_EQ(out, text);
}

TEST(Config, EnvelopeDefaultsAreOffAndItsSunStaysAboveTheHorizon) {
  const Config c;
  EXPECT_FALSE(c.envelope.camera_varies());
  EXPECT_FALSE(c.envelope.altimeter_varies());
  EXPECT_TRUE(parse_config("[envelope]\nsun_elevation_below_deg = 20\n", "e.toml").envelope.sun_varies());
  const std::string e = error_of("[envelope]\nsun_elevation_below_deg = 29.75\n");
  EXPECT_NE(e.find("envelope.sun_elevation_below_deg"), std::string::npos) << e;
  EXPECT_NE(e.find("[0.25, 30.0]"), std::string::npos) << e;
}

TEST(Config, OneValueSetByKey) {
  const Config c = with_config_value(Config{}, "camera.sun_elevation_deg", "20", "--param");
  EXPECT_DOUBLE_EQ(c.camera.sun_elevation_deg, 20.0);
  EXPECT_DOUBLE_EQ(c.camera.sun_azimuth_deg, Config{}.camera.sun_azimuth_deg);
  const Config d = with_config_value(c, "camera.renderer", "\"reference\"", "--param");
  EXPECT_EQ(d.camera.renderer, "reference");
  EXPECT_DOUBLE_EQ(d.camera.sun_elevation_deg, 20.0);
  auto fails = [](const std::string& key, const std::string& value) {
    try {
      with_config_value(Config{}, key, value, "--param");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(fails("camera.sun_elevation_dg", "20").find("sun_elevation_dg"), std::string::npos);
  EXPECT_NE(fails("camera.sun_elevation_deg", "95").find("camera.sun_elevation_deg"), std::string::npos);
  EXPECT_NE(fails("sun_elevation_deg", "20").find("SECTION.KEY"), std::string::npos);
  EXPECT_NE(fails("camera.exposure", "0.5\n[vehicle]").find("SECTION.KEY"), std::string::npos);
}

// Property: every key of every table, at and beyond its range ends and at the special
// values, is either taken or refused with InputError naming the key - never another
// exception.
TEST(Config, EveryKeyAtItsEndsIsAcceptedOrRefusedCleanly) {
  const std::vector<std::string> values = {"0",
                                           "-0.0",
                                           "1e308",
                                           "-1e308",
                                           "nan",
                                           "inf",
                                           "-inf",
                                           "9223372036854775807",
                                           "-9223372036854775808",
                                           "18446744073709551616",
                                           "-1",
                                           "1e-320",
                                           "0.5",
                                           "\"x\"",
                                           "true",
                                           "[1, 2]",
                                           "\"" + std::string(3000, 'a') + "\""};
  std::string section;
  int tried = 0, refused = 0;
  std::istringstream in(to_toml(Config{}));
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (line[0] == '[') {
      section = line.substr(1, line.size() - 2);
      continue;
    }
    const std::string key = line.substr(0, line.find(" = "));
    for (const std::string& v : values) {
      ++tried;
      const std::string text = "[" + section + "]\n" + key + " = " + v + "\n";
      try {
        (void)parse_config(text, "gen.toml");
      } catch (const InputError& e) {
        ++refused;
        const std::string m = e.what();
        EXPECT_NE(m.find("gen.toml"), std::string::npos) << text << m;
      } catch (const std::exception& e) {
        ADD_FAILURE() << text << "threw " << e.what();
      }
    }
  }
  std::printf("generated configuration values: %d tried, %d refused cleanly, the rest taken\n", tried, refused);
  EXPECT_GT(tried, 1000);
}
