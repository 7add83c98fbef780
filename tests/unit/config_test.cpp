// Configuration loading: the shipped files load, and every class of bad
// input fails with a message naming the file, the line and the field.

#include "config/scenario_config.h"
#include "config/vehicle_config.h"

#include "suspension/limits.pb.h"

#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <string>
#include <vector>

namespace suspension::config {
namespace {

const std::string kDeploy = SUSPENSION_DEPLOY_DIR;

// A minimal valid vehicle, as text, to break one thing at a time.
const char* kMinimal = R"(name: "test"
corner { id: "FL" x_m: 1.2 y_m: 0.8 }
corner { id: "FR" x_m: 1.2 y_m: -0.8 }
corner { id: "RL" x_m: -1.5 y_m: 0.8 }
corner { id: "RR" x_m: -1.5 y_m: -0.8 }
)";

Loaded<VehicleConfig> parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_vehicle_config(text, "test.pb.txt", overrides);
}

// The one error expected, with its position and field.
void expect_single_error(const Loaded<VehicleConfig>& loaded, int line, const std::string& field,
                         const std::string& reason_part) {
  ASSERT_EQ(loaded.errors.size(), 1u) << to_string(loaded.errors);
  const ConfigError& error = loaded.errors.front();
  EXPECT_EQ(error.file, "test.pb.txt");
  EXPECT_EQ(error.line, line) << error.to_string();
  EXPECT_GT(error.column, 0) << error.to_string();
  EXPECT_EQ(error.field, field) << error.to_string();
  EXPECT_NE(error.reason.find(reason_part), std::string::npos) << error.to_string();
  // The printed form is file:line:col: field: reason.
  EXPECT_EQ(error.to_string().rfind("test.pb.txt:" + std::to_string(line) + ":", 0), 0u) << error.to_string();
}

TEST(VehicleConfig, ShippedFilesLoad) {
  for (const char* name : {"sedan.pb.txt", "suv.pb.txt", "van6.pb.txt"}) {
    const auto loaded = load_vehicle_config(kDeploy + "/config/" + name);
    EXPECT_TRUE(loaded.ok()) << name << ":\n" << to_string(loaded.errors);
  }
}

TEST(VehicleConfig, SedanHasFourCornersAndVanSix) {
  const auto sedan = load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
  const auto van = load_vehicle_config(kDeploy + "/config/van6.pb.txt");
  ASSERT_TRUE(sedan.ok() && van.ok());
  EXPECT_EQ(sedan.value.corner_size(), 4);
  EXPECT_EQ(van.value.corner_size(), 6);
  EXPECT_EQ(corner_index(van.value, "MR"), 3);
  EXPECT_FALSE(corner_index(sedan.value, "MR").has_value());
}

TEST(VehicleConfig, SchemaDefaultsApplyToFieldsNotSet) {
  const auto loaded = parse(kMinimal);
  ASSERT_TRUE(loaded.ok()) << to_string(loaded.errors);
  const Corner& corner = loaded.value.corner(0);
  EXPECT_DOUBLE_EQ(corner.damper_actuator().damping_min_nspm(), 100.0);
  EXPECT_DOUBLE_EQ(corner.damper_actuator().damping_max_nspm(), 5000.0);
  EXPECT_DOUBLE_EQ(corner.sensors().body_accel().full_scale_mps2(), 20.0);
  EXPECT_FALSE(corner.sensors().wheel_accel().fitted());
  EXPECT_DOUBLE_EQ(loaded.value.sample_rate_hz(), 1000.0);
}

TEST(VehicleConfig, MissingFileIsNamed) {
  const auto loaded = load_vehicle_config("/nonexistent/vehicle.pb.txt");
  ASSERT_EQ(loaded.errors.size(), 1u);
  EXPECT_EQ(loaded.errors[0].file, "/nonexistent/vehicle.pb.txt");
  EXPECT_NE(loaded.errors[0].reason.find("cannot open"), std::string::npos);
}

TEST(VehicleConfig, TypeErrorNamesLineAndField) {
  const auto loaded = parse(std::string(kMinimal) + "body {\n  mass_kg: \"heavy\"\n}\n");
  expect_single_error(loaded, 7, "mass_kg", "double");
}

TEST(VehicleConfig, UnknownFieldIsAnError) {
  const auto loaded = parse(std::string(kMinimal) + "body { mas_kg: 1400 }\n");
  expect_single_error(loaded, 6, "mas_kg", "mas_kg");
}

TEST(VehicleConfig, SyntaxErrorIsLocated) {
  const auto loaded = parse(std::string(kMinimal) + "body { mass_kg: 1400\n");
  ASSERT_FALSE(loaded.ok());
  EXPECT_EQ(loaded.errors[0].file, "test.pb.txt");
  EXPECT_GE(loaded.errors[0].line, 6);
}

TEST(VehicleConfig, OutOfRangeValueNamesFieldPathAndLimit) {
  const auto loaded = parse(std::string(kMinimal) + "body {\n  mass_kg: -5\n}\n");
  expect_single_error(loaded, 7, "body.mass_kg", "must be > 0");
}

TEST(VehicleConfig, OutOfRangeInsideACorner) {
  std::string text = kMinimal;
  text.replace(text.find("corner { id: \"FR\" x_m: 1.2 y_m: -0.8 }"), 38,
               "corner { id: \"FR\" x_m: 1.2 y_m: -0.8 unsprung_mass_kg: 0 }");
  const auto loaded = parse(text);
  expect_single_error(loaded, 3, "corner[1].unsprung_mass_kg", "must be > 0");
}

TEST(VehicleConfig, NonFiniteValueIsRejected) {
  const auto loaded = parse(std::string(kMinimal) + "body { cog_height_m: nan }\n");
  expect_single_error(loaded, 6, "body.cog_height_m", "not a finite number");
}

TEST(VehicleConfig, DuplicateCornerIsNamed) {
  std::string text = kMinimal;
  text.replace(text.find("\"RR\""), 4, "\"FL\"");
  const auto loaded = parse(text);
  expect_single_error(loaded, 5, "corner[3].id", "duplicate corner id 'FL'");
}

TEST(VehicleConfig, MissingRequiredFieldIsNamed) {
  const auto loaded = parse(std::string(kMinimal) + "corner { id: \"X\" x_m: 0 }\n");
  expect_single_error(loaded, 6, "corner[4].y_m", "required");
}

TEST(VehicleConfig, DampingMinMustBeBelowMax) {
  const auto loaded =
      parse(std::string(kMinimal) +
            "corner { id: \"M\" x_m: 0 y_m: 0.8\n"
            "  damper_actuator { damping_min_nspm: 3000 damping_max_nspm: 2000 fail_safe_damping_nspm: 2500 }\n"
            "}\n");
  ASSERT_FALSE(loaded.ok());
  bool found = false;
  for (const auto& error : loaded.errors) {
    if (error.field == "corner[4].damper_actuator.damping_min_nspm") {
      found = true;
      EXPECT_EQ(error.line, 7) << error.to_string();
    }
  }
  EXPECT_TRUE(found) << to_string(loaded.errors);
}

TEST(VehicleConfig, CornersOnBothSidesAndTwoAxles) {
  const auto one_side =
      parse("name: \"x\"\ncorner { id: \"A\" x_m: 1 y_m: 0.8 }\ncorner { id: \"B\" x_m: -1 y_m: 0.8 }\n");
  ASSERT_FALSE(one_side.ok());
  EXPECT_NE(to_string(one_side.errors).find("no corner on the right side"), std::string::npos);
  const auto one_axle =
      parse("name: \"x\"\ncorner { id: \"A\" x_m: 1 y_m: 0.8 }\ncorner { id: \"B\" x_m: 1 y_m: -0.8 }\n");
  ASSERT_FALSE(one_axle.ok());
  EXPECT_NE(to_string(one_axle.errors).find("two axles"), std::string::npos);
}

TEST(VehicleConfig, AntiRollBarMustNameKnownCorners) {
  const auto loaded =
      parse(std::string(kMinimal) + "anti_roll_bar { left_corner: \"FL\" right_corner: \"XX\" stiffness_npm: 1000 }\n");
  expect_single_error(loaded, 6, "anti_roll_bar[0].right_corner", "unknown corner 'XX'");
}

TEST(VehicleConfig, CurrentMapMustBeMonotonic) {
  const auto loaded = parse(std::string(kMinimal) +
                            "corner { id: \"M\" x_m: 0 y_m: 0.8 damper_actuator {\n"
                            "  current_map { current_a: 0.2 damping_nspm: 4000 }\n"
                            "  current_map { current_a: 0.6 damping_nspm: 4500 }\n"
                            "} }\n");
  expect_single_error(loaded, 8, "corner[4].damper_actuator.current_map[1]", "must not rise");
}

TEST(VehicleConfig, ProfileFileMustExist) {
  const auto loaded = parse(std::string(kMinimal) + "dds { profile_file: \"nowhere.xml\" }\n");
  expect_single_error(loaded, 6, "dds.profile_file", "no such file");
}

TEST(VehicleConfig, OverridesSetFieldsByIndexAndById) {
  const auto loaded = parse(kMinimal, {"corner[FR].spring_stiffness_npm=25000", "corner[0].x_m=1.25",
                                       "controller.kind=LQ", "name=\"other\"", "body.mass_kg=1500"});
  ASSERT_TRUE(loaded.ok()) << to_string(loaded.errors);
  EXPECT_DOUBLE_EQ(loaded.value.corner(1).spring_stiffness_npm(), 25000.0);
  EXPECT_DOUBLE_EQ(loaded.value.corner(0).x_m(), 1.25);
  EXPECT_EQ(loaded.value.controller().kind(), ControllerConfig::LQ);
  EXPECT_EQ(loaded.value.name(), "other");
  EXPECT_DOUBLE_EQ(loaded.value.body().mass_kg(), 1500.0);
}

TEST(VehicleConfig, OverridesAreValidatedLikeTheFile) {
  const auto loaded = parse(kMinimal, {"corner[RL].unsprung_mass_kg=-3"});
  ASSERT_EQ(loaded.errors.size(), 1u) << to_string(loaded.errors);
  EXPECT_EQ(loaded.errors[0].file, "--set");
  EXPECT_EQ(loaded.errors[0].field, "corner[2].unsprung_mass_kg");
  EXPECT_NE(loaded.errors[0].reason.find("must be > 0"), std::string::npos);
}

TEST(VehicleConfig, SideWindowMustFitInTheLookAhead) {
  const auto loaded =
      parse(kMinimal, {"estimator.excitation_lookahead_s=0.005", "estimator.side_velocity_half_window_s=0.01"});
  ASSERT_EQ(loaded.errors.size(), 1u) << to_string(loaded.errors);
  EXPECT_EQ(loaded.errors[0].field, "estimator.side_velocity_half_window_s");
  EXPECT_NE(loaded.errors[0].reason.find("excitation_lookahead_s"), std::string::npos);
}

TEST(VehicleConfig, RealisationHorizonMustReachPastTheValvesDeadTime) {
  const auto loaded = parse(kMinimal, {"controller.realisation_horizon_s=0.002"});
  ASSERT_EQ(loaded.errors.size(), 1u) << to_string(loaded.errors);
  EXPECT_EQ(loaded.errors[0].field, "controller.realisation_horizon_s");
  EXPECT_NE(loaded.errors[0].reason.find("dead time"), std::string::npos);
  EXPECT_TRUE(parse(kMinimal, {"controller.realisation_horizon_s=0.01"}).ok());
  EXPECT_TRUE(parse(kMinimal, {"controller.realisation_horizon_s=0"}).ok());
}

TEST(VehicleConfig, BadOverridesAreNamed) {
  struct Case {
    std::string assignment;
    std::string field;
    std::string reason;
  };
  const Case cases[] = {
      {"body.mass=3", "body.mass", "no such field"},
      {"corner[XX].x_m=1", "corner", "no element [XX]"},
      {"corner[9].x_m=1", "corner", "no element [9]"},
      {"body.mass_kg=heavy", "body.mass_kg", "cannot read 'heavy' as double"},
      {"controller.kind=FUZZY", "controller.kind", "cannot read 'FUZZY'"},
      {"body", "", "expected path.to.field=value"},
      {"body=1", "body", "is a message"},
  };
  for (const auto& c : cases) {
    const auto loaded = parse(kMinimal, {c.assignment});
    ASSERT_EQ(loaded.errors.size(), 1u) << c.assignment << "\n" << to_string(loaded.errors);
    EXPECT_EQ(loaded.errors[0].file, "--set");
    EXPECT_EQ(loaded.errors[0].field, c.field) << c.assignment;
    EXPECT_NE(loaded.errors[0].reason.find(c.reason), std::string::npos) << loaded.errors[0].to_string();
  }
}

TEST(Scenario, ScenarioErrorsNameTheirField) {
  const auto vehicle = parse(kMinimal);
  ASSERT_TRUE(vehicle.ok());
  const auto loaded = parse_scenario(
      "name: \"s\"\nduration_s: 10\n"
      "fault { corner: \"XX\" type: BODY_ACCEL_OFFSET start_s: 2 magnitude: 0.6 }\n"
      "fault { corner: \"FL\" type: SENSOR_STUCK start_s: 2 }\n"
      "fault { corner: \"FL\" type: CORNER_LOST start_s: 2 magnitude: 1 }\n",
      "s.pb.txt", {}, &vehicle.value);
  ASSERT_EQ(loaded.errors.size(), 3u) << to_string(loaded.errors);
  const std::string all = to_string(loaded.errors);
  EXPECT_NE(all.find("s.pb.txt:3:9: fault[0].corner: unknown corner 'XX'"), std::string::npos) << all;
  EXPECT_NE(all.find("s.pb.txt:4:1: fault[1].channel: SENSOR_STUCK needs the sensor channel"), std::string::npos)
      << all;
  EXPECT_NE(all.find("fault[2].type: CORNER_LOST cannot be injected"), std::string::npos) << all;
}

TEST(Scenario, MissingDurationIsNamed) {
  const auto loaded = parse_scenario("name: \"s\"\n", "s.pb.txt");
  ASSERT_EQ(loaded.errors.size(), 1u) << to_string(loaded.errors);
  EXPECT_EQ(loaded.errors[0].field, "duration_s");
}

TEST(Scenario, AWarmUpThatOutlastsTheRunIsRefused) {
  // The ride metrics start after warmup_s (default 1 s): a run that ends
  // first would score nothing.
  const auto refused = parse_scenario("name: \"s\"\nduration_s: 0.5\n", "s.pb.txt");
  ASSERT_EQ(refused.errors.size(), 1u) << to_string(refused.errors);
  EXPECT_EQ(refused.errors[0].field, "warmup_s");
  EXPECT_NE(refused.errors[0].reason.find("not below duration_s (0.5 s)"), std::string::npos)
      << to_string(refused.errors);
  EXPECT_TRUE(parse_scenario("name: \"s\"\nduration_s: 0.5\nwarmup_s: 0.4\n", "s.pb.txt").ok());
}

TEST(Scenario, ShippedScenariosLoadOnTheSedan) {
  const auto sedan = load_vehicle_config(kDeploy + "/config/sedan.pb.txt");
  ASSERT_TRUE(sedan.ok());
  const std::filesystem::path dir = kDeploy + "/scenarios";
  int count = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".txt") continue;
    const auto loaded = load_scenario(entry.path().string(), {}, &sedan.value);
    EXPECT_TRUE(loaded.ok()) << entry.path() << ":\n" << to_string(loaded.errors);
    ++count;
  }
  EXPECT_GT(count, 0);
}

// Every number a configuration or scenario takes has a physical range, so
// that no value of a file (1e308, 1e-300) reaches a model unchecked
// (issue 22). Walked over the schema, so a new field cannot forget it.
void expect_every_number_bounded(const google::protobuf::Descriptor* d, const std::string& path,
                                 std::set<const google::protobuf::Descriptor*>& seen,
                                 std::vector<std::string>& missing) {
  using google::protobuf::FieldDescriptor;
  if (!seen.insert(d).second) return;
  for (int i = 0; i < d->field_count(); ++i) {
    const FieldDescriptor* fd = d->field(i);
    const std::string name = path + "." + fd->name();
    if (fd->cpp_type() == FieldDescriptor::CPPTYPE_MESSAGE) {
      expect_every_number_bounded(fd->message_type(), name, seen, missing);
      continue;
    }
    const bool numeric =
        fd->cpp_type() == FieldDescriptor::CPPTYPE_DOUBLE || fd->cpp_type() == FieldDescriptor::CPPTYPE_FLOAT ||
        fd->cpp_type() == FieldDescriptor::CPPTYPE_INT32 || fd->cpp_type() == FieldDescriptor::CPPTYPE_INT64 ||
        fd->cpp_type() == FieldDescriptor::CPPTYPE_UINT32 || fd->cpp_type() == FieldDescriptor::CPPTYPE_UINT64;
    if (!numeric) continue;
    if (name == "Scenario.seed") continue;  // any seed is a seed
    const auto& bounds = fd->options().GetExtension(limits);
    if (!bounds.has_min() || !bounds.has_max()) missing.push_back(name);
  }
}

TEST(Schema, EveryNumberOfAConfigAndAScenarioHasARange) {
  std::set<const google::protobuf::Descriptor*> seen;
  std::vector<std::string> missing;
  expect_every_number_bounded(VehicleConfig::descriptor(), "VehicleConfig", seen, missing);
  expect_every_number_bounded(Scenario::descriptor(), "Scenario", seen, missing);
  std::string all;
  for (const auto& m : missing) all += "  " + m + "\n";
  EXPECT_TRUE(missing.empty()) << "numbers without a min and max in (limits):\n" << all;
  EXPECT_GT(seen.size(), 10u);
}

TEST(Scenario, AFaultMagnitudeOutsideItsTypesRangeIsNamed) {
  const auto vehicle = parse(kMinimal);
  ASSERT_TRUE(vehicle.ok());
  struct Case {
    const char* fault;
    const char* expect;
  };
  const Case cases[] = {
      {R"(type: DAMPING_CHANGE magnitude: 1e308)", "value 1e+308 out of range"},
      {R"(type: DAMPING_CHANGE magnitude: -1e308)", "value -1e+308 out of range"},
      {R"(type: DAMPING_CHANGE magnitude: 11)", "out of range for DAMPING_CHANGE: must be in [0, 10]"},
      {R"(type: DAMPING_CHANGE magnitude: -0.1)", "out of range for DAMPING_CHANGE"},
      {R"(type: BODY_ACCEL_GAIN magnitude: 1e6)", "out of range for BODY_ACCEL_GAIN"},
      {R"(type: DEFLECTION_OFFSET magnitude: 2)", "out of range for DEFLECTION_OFFSET: must be in [-0.5, 0.5] m"},
      {R"(type: FRICTION_INCREASE magnitude: -5)", "out of range for FRICTION_INCREASE"},
      {R"(type: ACTUATOR_SLOW magnitude: 0)", "out of range for ACTUATOR_SLOW"},
      {R"(type: SENSOR_NOISE channel: CHANNEL_BODY_ACCEL magnitude: 1e9)", "out of range"},
      {R"(type: BODY_MASS_CHANGE magnitude: -300)", "takes more than half of corner FL's share"},
  };
  for (const auto& c : cases) {
    const std::string text =
        std::string("name: \"s\"\nduration_s: 10\nfault { corner: \"FL\" start_s: 2 ") + c.fault + " }\n";
    const auto loaded = parse_scenario(text, "s.pb.txt", {}, &vehicle.value);
    ASSERT_FALSE(loaded.ok()) << c.fault;
    const std::string all = to_string(loaded.errors);
    EXPECT_NE(all.find("s.pb.txt:3:"), std::string::npos) << all;
    EXPECT_NE(all.find("fault[0].magnitude"), std::string::npos) << all;
    EXPECT_NE(all.find(c.expect), std::string::npos) << c.fault << ": " << all;
  }
  // In range, each is taken.
  for (const char* fault : {"type: DAMPING_CHANGE magnitude: 0.65", "type: BODY_MASS_CHANGE magnitude: 100",
                            "type: DEFLECTION_OFFSET magnitude: -0.01", "type: ACTUATOR_SLOW magnitude: 4"}) {
    const std::string text =
        std::string("name: \"s\"\nduration_s: 10\nfault { corner: \"FL\" start_s: 2 ") + fault + " }\n";
    const auto loaded = parse_scenario(text, "s.pb.txt", {}, &vehicle.value);
    EXPECT_TRUE(loaded.ok()) << fault << ": " << to_string(loaded.errors);
  }
}

TEST(VehicleConfig, AbsurdWeightsAndConstantsAreRefused) {
  for (const char* set : {"controller.lq_weight_body_accel=1e300", "controller.lq_weight_force=1e-300",
                          "controller.observer_force_intensity_n2ps=1e-300", "body.roll_inertia_kgm2=1e300"}) {
    const auto loaded = parse(kMinimal, {set});
    ASSERT_FALSE(loaded.ok()) << set;
    EXPECT_NE(to_string(loaded.errors).find("out of range"), std::string::npos) << to_string(loaded.errors);
  }
}

TEST(VehicleConfig, OnlyARegularFileOfBoundedSizeIsRead) {
  for (const char* path : {"/dev/zero", "/dev/null", "/tmp"}) {
    const auto loaded = load_vehicle_config(path);
    ASSERT_EQ(loaded.errors.size(), 1u) << path;
    EXPECT_NE(loaded.errors[0].reason.find("not a regular file"), std::string::npos) << loaded.errors[0].to_string();
  }
  const auto dir = std::filesystem::temp_directory_path() / ("config_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const auto from_fifo = load_vehicle_config(fifo.string());  // would block forever if opened
  ASSERT_EQ(from_fifo.errors.size(), 1u);
  EXPECT_NE(from_fifo.errors[0].reason.find("a FIFO"), std::string::npos) << from_fifo.errors[0].to_string();
  const auto big = dir / "big.pb.txt";
  {
    std::ofstream out(big);
    out << std::string(5u << 20, ' ');
  }
  const auto from_big = load_vehicle_config(big.string());
  ASSERT_EQ(from_big.errors.size(), 1u);
  EXPECT_NE(from_big.errors[0].reason.find("more than the"), std::string::npos) << from_big.errors[0].to_string();
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace suspension::config
