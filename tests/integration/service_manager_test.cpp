// The services under a service manager (issue 27): a small listener plays
// systemd's side of the sd_notify protocol (a datagram socket named by
// NOTIFY_SOCKET) for a real corner and supervisor process. Each says
// READY=1 once up, feeds the watchdog (WATCHDOG_USEC) from its loop while
// it runs, says STOPPING=1 at SIGTERM and feeds it no more; without a
// socket, or with one nobody listens on, it runs and stops as always.

#include "process.h"

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace suspension::test {
namespace {

using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

std::string g_bin, g_deploy, g_out;

std::string config_path() {
  return g_deploy + "/config/sedan.pb.txt";
}

std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// systemd's end: one datagram per notification, with when it came.
class NotifyListener {
 public:
  explicit NotifyListener(const std::string& path) : path_(path) {
    std::filesystem::remove(path_);
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un address{};
    address.sun_family = AF_UNIX;
    std::strncpy(address.sun_path, path_.c_str(), sizeof address.sun_path - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) == 0;
    timeval timeout{0, 50'000};
    ::setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &timeout, sizeof timeout);
  }
  ~NotifyListener() {
    if (fd_ >= 0) ::close(fd_);
    std::filesystem::remove(path_);
  }
  bool bound() const { return bound_; }

  struct Message {
    Clock::time_point at;
    std::string text;
  };
  // What came within `duration`; stops early after a message containing
  // `stop_at` (if given).
  std::vector<Message> receive_until(const std::string& stop_at, Clock::duration duration) {
    std::vector<Message> out;
    const auto until = Clock::now() + duration;
    char buffer[4096];
    while (Clock::now() < until) {
      const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) continue;
      out.push_back({Clock::now(), std::string(buffer, static_cast<std::size_t>(n))});
      if (!stop_at.empty() && out.back().text.find(stop_at) != std::string::npos) break;
    }
    return out;
  }
  std::vector<Message> receive_for(Clock::duration duration) { return receive_until({}, duration); }

 private:
  std::string path_;
  int fd_ = -1;
  bool bound_ = false;
};

bool contains(const std::vector<NotifyListener::Message>& messages, const std::string& what) {
  for (const auto& m : messages) {
    if (m.text.find(what) != std::string::npos) return true;
  }
  return false;
}

int count(const std::vector<NotifyListener::Message>& messages, const std::string& what) {
  int n = 0;
  for (const auto& m : messages) n += m.text.find(what) != std::string::npos ? 1 : 0;
  return n;
}

// The environment a unit with Type=notify and WatchdogSec= gives its process
// (inherited by the child, then taken away again).
class ManagedEnvironment {
 public:
  ManagedEnvironment(const std::string& socket, const char* watchdog_usec) {
    ::setenv("NOTIFY_SOCKET", socket.c_str(), 1);
    if (watchdog_usec != nullptr) ::setenv("WATCHDOG_USEC", watchdog_usec, 1);
  }
  ~ManagedEnvironment() {
    ::unsetenv("NOTIFY_SOCKET");
    ::unsetenv("WATCHDOG_USEC");
  }
};

struct Service {
  std::string name;
  std::vector<std::string> argv;
};

std::vector<Service> services() {
  return {{"corner", {g_bin + "/services/corner/suspension-corner", "--corner", "FL", "--config", config_path()}},
          {"supervisor", {g_bin + "/services/supervisor/suspension-supervisor", "--config", config_path()}}};
}

TEST(ServiceManager, ReadyThenTheWatchdogFromTheLoopThenStoppingAndNoMoreFeeding) {
  for (const auto& service : services()) {
    SCOPED_TRACE(service.name);
    const std::string dir = g_out + "/" + service.name;
    std::filesystem::create_directories(dir);
    NotifyListener listener(dir + "/notify.sock");
    ASSERT_TRUE(listener.bound());
    // 400 ms: fed at least every 200 ms.
    std::optional<ChildProcess> child;
    {
      ManagedEnvironment environment(dir + "/notify.sock", "400000");
      child.emplace(service.argv, dir + "/log.txt");
    }
    const auto ready = listener.receive_until("READY=1", 20s);
    ASSERT_TRUE(contains(ready, "READY=1")) << read_file(dir + "/log.txt");
    EXPECT_TRUE(contains(ready, "STATUS=" + service.name)) << ready.back().text;
    // Running: the watchdog is fed, about every 200 ms (loose: a shared
    // 2-core host; systemd would restart it only after 400 ms without).
    const auto running = listener.receive_for(2s);
    const int feeds = count(running, "WATCHDOG=1");
    EXPECT_GE(feeds, 5) << "fed " << feeds << " times in 2 s";
    EXPECT_LE(feeds, 20) << "fed " << feeds << " times in 2 s: more than half the interval asks";
    // Stopped by the loop's own stop: STOPPING=1, then nothing.
    child->kill(SIGTERM);
    const auto stopping = listener.receive_until("STOPPING=1", 10s);
    ASSERT_TRUE(contains(stopping, "STOPPING=1")) << read_file(dir + "/log.txt");
    const auto after = listener.receive_for(1s);
    EXPECT_EQ(count(after, "WATCHDOG=1"), 0) << "fed after STOPPING=1";
    EXPECT_EQ(child->wait(), 0) << read_file(dir + "/log.txt");
  }
}

TEST(ServiceManager, AStoppedProcessFeedsNothingAndFeedsAgainWhenItGoesOn) {
  const std::string dir = g_out + "/sigstop";
  std::filesystem::create_directories(dir);
  NotifyListener listener(dir + "/notify.sock");
  ASSERT_TRUE(listener.bound());
  std::optional<ChildProcess> child;
  {
    ManagedEnvironment environment(dir + "/notify.sock", "400000");
    child.emplace(services()[1].argv, dir + "/log.txt");
  }
  ASSERT_TRUE(contains(listener.receive_until("READY=1", 20s), "READY=1"));
  // What systemd sees of a hung loop: no feeding for longer than the
  // interval (it would restart the service).
  child->kill(SIGSTOP);
  listener.receive_for(100ms);  // what was on its way
  EXPECT_EQ(count(listener.receive_for(1s), "WATCHDOG=1"), 0);
  child->kill(SIGCONT);
  EXPECT_GE(count(listener.receive_for(1s), "WATCHDOG=1"), 2);
  child->kill(SIGTERM);
  EXPECT_EQ(child->wait(), 0);
}

TEST(ServiceManager, WithoutAWatchdogOnlyReadyAndWithNobodyListeningItRunsAsAlways) {
  const std::string dir = g_out + "/no_watchdog";
  std::filesystem::create_directories(dir);
  {
    NotifyListener listener(dir + "/notify.sock");
    ASSERT_TRUE(listener.bound());
    std::optional<ChildProcess> child;
    {
      ManagedEnvironment environment(dir + "/notify.sock", nullptr);
      child.emplace(services()[0].argv, dir + "/log.txt");
    }
    ASSERT_TRUE(contains(listener.receive_until("READY=1", 20s), "READY=1"));
    EXPECT_EQ(count(listener.receive_for(1s), "WATCHDOG=1"), 0);
    child->kill(SIGTERM);
    EXPECT_EQ(child->wait(), 0);
  }
  // A socket nobody listens on (a unit whose manager went away): the
  // notifications fail quietly, the service runs and stops as always.
  ChildProcess child = [&] {
    ManagedEnvironment environment(dir + "/nobody.sock", "400000");
    return ChildProcess(services()[0].argv, dir + "/nobody.txt");
  }();
  std::this_thread::sleep_for(3s);
  EXPECT_TRUE(child.alive()) << read_file(dir + "/nobody.txt");
  child.kill(SIGTERM);
  EXPECT_EQ(child.wait(), 0) << read_file(dir + "/nobody.txt");
  EXPECT_NE(read_file(dir + "/nobody.txt").find("running"), std::string::npos);
}

}  // namespace
}  // namespace suspension::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  for (int i = 1; i + 1 < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--bin")
      suspension::test::g_bin = argv[++i];
    else if (flag == "--deploy")
      suspension::test::g_deploy = argv[++i];
    else if (flag == "--out")
      suspension::test::g_out = argv[++i];
  }
  if (suspension::test::g_bin.empty() || suspension::test::g_deploy.empty() || suspension::test::g_out.empty()) {
    std::fprintf(stderr, "usage: service_manager_test --bin DIR --deploy DIR --out DIR [gtest flags]\n");
    return 2;
  }
  return RUN_ALL_TESTS();
}
