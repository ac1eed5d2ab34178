#include "analysis/tuning_report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

extern char** environ;

namespace sdre {

namespace {

// The script's exit code (or -1) and its stderr; stdin and stdout on /dev/null, no shell.
struct ScriptRun {
  bool started = false;
  int exit_code = -1;
  std::string stderr_text;
  std::string error;
};

ScriptRun run_script(const std::vector<std::string>& args) {
  ScriptRun result;
  int fds[2];
  if (pipe2(fds, O_CLOEXEC) != 0) {
    result.error = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, fds[1], STDERR_FILENO);
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(fds[1]);
  if (rc != 0) {
    close(fds[0]);
    result.error = "cannot run " + args[0] + ": " + std::strerror(rc);
    return result;
  }
  result.started = true;
  std::array<char, 4096> buffer{};
  for (;;) {
    const ssize_t n = read(fds[0], buffer.data(), buffer.size());
    if (n > 0) {
      result.stderr_text.append(buffer.data(), static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(fds[0]);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  while (!result.stderr_text.empty() &&
         (result.stderr_text.back() == '\n' || result.stderr_text.back() == ' ')) {
    result.stderr_text.pop_back();
  }
  return result;
}

}  // namespace

std::string tuning_report_script() {
  return (std::filesystem::path(SDRE_SOURCE_DIR) / "analysis" / "plots" / "tuning_report.py")
      .string();
}

ReportResult write_tuning_report(const std::string& dir) {
  ReportResult report;
  const std::string script = tuning_report_script();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(script, ec)) {
    report.message = "tuning report: the plotting script " + script + " is missing";
    return report;
  }
  const ScriptRun run = run_script({SDRE_SYSTEM_PYTHON, script, dir});
  report.message = run.stderr_text;
  if (!run.started) {
    report.message = "tuning report: " + run.error;
    return report;
  }
  if (run.exit_code != 0) {
    if (report.message.empty()) {
      report.message =
          "tuning report: " + script + " exited with code " + std::to_string(run.exit_code);
    }
    return report;
  }
  const std::filesystem::path html = std::filesystem::path(dir) / "tuning.html";
  if (!std::filesystem::is_regular_file(html, ec)) {
    report.message = "tuning report: " + script + " wrote no " + html.string();
    return report;
  }
  report.ok = true;
  report.html_path = html.string();
  return report;
}

}  // namespace sdre
