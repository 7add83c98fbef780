#include "process.h"

#include <gtest/gtest.h>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

extern char** environ;

namespace suspension::test {
namespace {

// When this test process started (static initialisation, before main).
const auto g_started = std::chrono::steady_clock::now();

std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

std::chrono::steady_clock::time_point test_deadline() {
  constexpr int kMarginS = 20, kWithoutTimeoutS = 600;
  const char* timeout = std::getenv("SUSPENSION_TEST_TIMEOUT_S");
  const int timeout_s = timeout != nullptr ? std::atoi(timeout) : 0;
  return g_started + std::chrono::seconds(timeout_s > kMarginS ? timeout_s - kMarginS : kWithoutTimeoutS);
}

std::string threads_of(pid_t pid) {
  std::string out;
  const std::filesystem::path tasks = "/proc/" + std::to_string(pid) + "/task";
  std::error_code error;
  for (const auto& task : std::filesystem::directory_iterator(tasks, error)) {
    const std::string stat = slurp(task.path() / "stat");
    const auto name_end = stat.rfind(')');
    const std::string state = name_end == std::string::npos ? "?" : stat.substr(name_end + 2, 1);
    std::string name = slurp(task.path() / "comm");
    if (!name.empty() && name.back() == '\n') name.pop_back();
    out.append(task.path().filename().string()).append(" ").append(name);
    out.append(" state ").append(state).append(" wchan ").append(slurp(task.path() / "wchan"));
    out.append(" syscall ").append(slurp(task.path() / "syscall"));
  }
  return out;
}

ChildProcess::ChildProcess(const std::vector<std::string>& argv, const std::string& log_path) {
  for (const auto& arg : argv) command_.append(command_.empty() ? "" : " ").append(arg);
  std::vector<char*> args;
  args.reserve(argv.size() + 1);
  for (const auto& arg : argv) args.push_back(const_cast<char*>(arg.c_str()));
  args.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  if (!log_path.empty()) {
    posix_spawn_file_actions_addopen(&actions, 1, log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
  }
  const int rc = posix_spawn(&pid_, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  if (rc != 0) {
    pid_ = -1;
    throw std::runtime_error("cannot start " + argv.at(0));
  }
}

bool ChildProcess::alive() {
  if (pid_ <= 0) return false;
  int status = 0;
  const pid_t r = waitpid(pid_, &status, WNOHANG);
  if (r == 0) return true;
  if (r == pid_) {
    exit_code_ = code_of(status);
    pid_ = -1;
  }
  return false;
}

ChildProcess::~ChildProcess() {
  if (pid_ > 0) {
    ::kill(pid_, SIGKILL);
    reap();
  }
}

void ChildProcess::kill(int signal) {
  if (pid_ > 0) ::kill(pid_, signal);
}

int ChildProcess::code_of(int status) {
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

int ChildProcess::wait() {
  const auto left =
      std::chrono::duration_cast<std::chrono::milliseconds>(test_deadline() - std::chrono::steady_clock::now());
  if (const auto code = wait_for(std::max(left, std::chrono::milliseconds(0)))) return *code;
  const std::string threads = threads_of(pid_);
  ::kill(pid_, SIGABRT);
  if (!wait_for(std::chrono::seconds(5))) ::kill(pid_, SIGKILL);
  const int code = reap();
  ADD_FAILURE() << command_ << "\nwas still running at the test's deadline ("
                << std::chrono::duration_cast<std::chrono::seconds>(test_deadline() - g_started).count()
                << " s after the test started); its threads:\n"
                << threads << "sent SIGABRT (a service writes its stack to its log), exit " << code;
  return code;
}

int ChildProcess::reap() {
  if (pid_ <= 0) return exit_code_;
  int status = 0;
  pid_t reaped = -1;
  do {
    reaped = waitpid(pid_, &status, 0);
  } while (reaped < 0 && errno == EINTR);
  exit_code_ = reaped == pid_ ? code_of(status) : -1;  // -1: not ours to wait on any more
  pid_ = -1;
  return exit_code_;
}

std::optional<int> ChildProcess::wait_for(std::chrono::milliseconds timeout) {
  const auto give_up = std::chrono::steady_clock::now() + timeout;
  while (alive()) {
    if (std::chrono::steady_clock::now() >= give_up) return std::nullopt;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return exit_code_;
}

}  // namespace suspension::test
