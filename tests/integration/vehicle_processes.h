#pragma once
// The sedan's services as processes for the multi-process tests
// (distributed_test, recording_test): where the programs are, a fresh
// output folder per test, and the supervisor and four corners started and
// stopped as a unit.

#include "process.h"

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

namespace suspension::test {

using namespace std::chrono_literals;

inline std::string g_bin, g_deploy, g_out;  // --bin, --deploy, --out
inline const std::vector<std::string> kCorners = {"FL", "FR", "RL", "RR"};

// --bin, --deploy and --out from a test's command line (other flags are
// the caller's); false if one is missing.
inline bool take_vehicle_flags(int argc, char** argv) {
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--bin") {
      g_bin = argv[++i];
    } else if (flag == "--deploy") {
      g_deploy = argv[++i];
    } else if (flag == "--out") {
      g_out = argv[++i];
    }
  }
  return !g_bin.empty() && !g_deploy.empty() && !g_out.empty();
}

// The value of `flag` on a test's command line ("" if absent).
inline std::string flag_value(int argc, char** argv, const std::string& flag) {
  for (int i = 1; i + 1 < argc; ++i) {
    if (argv[i] == flag) return argv[i + 1];
  }
  return {};
}

inline std::string config_path() {
  return g_deploy + "/config/sedan.pb.txt";
}
inline std::string corner_bin() {
  return g_bin + "/services/corner/suspension-corner";
}
inline std::string supervisor_bin() {
  return g_bin + "/services/supervisor/suspension-supervisor";
}
inline std::string sim_bin() {
  return g_bin + "/tools/sim/suspension-sim";
}

inline std::string out_dir(const std::string& test) {
  std::string dir = g_out + "/" + test;
  // The attempt before stays beside it (a failure's logs survive a rerun).
  if (std::filesystem::exists(dir)) {
    std::filesystem::remove_all(dir + ".previous");
    std::filesystem::rename(dir, dir + ".previous");
  }
  std::filesystem::create_directories(dir);
  return dir;
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline bool wait_until(const std::function<bool()>& condition, std::chrono::milliseconds timeout) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < give_up) {
    if (condition()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return condition();
}

// Every service of the sedan as a process, logs in `dir`.
class Services {
 public:
  Services(std::string dir, std::string clock, std::string snapshot_dir = "", std::vector<std::string> sets = {})
      : dir_(std::move(dir)),
        clock_(std::move(clock)),
        snapshot_dir_(std::move(snapshot_dir)),
        sets_(std::move(sets)) {}

  void start_all() {
    start_supervisor();
    for (const auto& c : kCorners) start_corner(c);
  }
  void start_supervisor() {
    std::vector<std::string> argv{supervisor_bin(), "--config", config_path(), "--clock", clock_};
    if (!snapshot_dir_.empty()) {
      argv.insert(argv.end(), {"--fault-memory", snapshot_dir_ + "/supervisor.faults", "--snapshot",
                               snapshot_dir_ + "/supervisor.snapshot", "--snapshot-period", "0.5"});
    }
    supervisor_ = std::make_unique<ChildProcess>(with_sets(argv), dir_ + "/supervisor.log");
  }
  void start_corner(const std::string& id) {
    std::vector<std::string> argv{corner_bin(), "--corner", id, "--config", config_path(), "--clock", clock_};
    if (!snapshot_dir_.empty()) {
      argv.insert(argv.end(), {"--snapshot", snapshot_dir_ + "/" + id + ".snapshot", "--snapshot-period", "0.5"});
    }
    corners_[index(id)] = std::make_unique<ChildProcess>(with_sets(argv), dir_ + "/corner_" + id + ".log");
  }
  ChildProcess& corner(const std::string& id) { return *corners_[index(id)]; }
  ChildProcess& supervisor() { return *supervisor_; }
  // SIGTERM to everything still running; true if every one exited 0.
  bool stop() {
    bool clean = true;
    // Says who did not exit 0 (a crash while shutting down shows as 128 + signal).
    auto stop_one = [&](std::unique_ptr<ChildProcess>& p, const std::string& name) {
      if (p && p->alive()) {
        p->kill(SIGTERM);
        const int code = p->wait();
        if (code != 0) std::fprintf(stderr, "%s exited %d on SIGTERM\n", name.c_str(), code);
        clean = code == 0 && clean;
      }
    };
    for (std::size_t i = 0; i < corners_.size(); ++i) stop_one(corners_[i], "suspension-corner " + kCorners[i]);
    stop_one(supervisor_, "suspension-supervisor");
    return clean;
  }
  std::string log(const std::string& name) const { return read_file(dir_ + "/" + name + ".log"); }

 private:
  static std::size_t index(const std::string& id) {
    for (std::size_t i = 0; i < kCorners.size(); ++i) {
      if (kCorners[i] == id) return i;
    }
    throw std::invalid_argument(id);
  }
  std::vector<std::string> with_sets(std::vector<std::string> argv) const {
    for (const auto& set : sets_) argv.insert(argv.end(), {"--set", set});
    return argv;
  }
  std::string dir_, clock_, snapshot_dir_;
  std::vector<std::string> sets_;
  std::unique_ptr<ChildProcess> supervisor_;
  std::array<std::unique_ptr<ChildProcess>, 4> corners_;
};

}  // namespace suspension::test
