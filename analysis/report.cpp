#include "analysis/report.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <vector>

#include "analysis/resources.hpp"

namespace sdre {

namespace {

struct ProcessResult {
  bool started = false;
  int exit_code = -1;  // -1 unless the process exited normally
  int signal = 0;      // the signal that ended it, if any
  std::string stderr_text;
  std::string error;  // why it could not be started
};

// Runs argv[0] (an absolute path) with stdin and stdout on /dev/null, collecting stderr.
ProcessResult run_capturing_stderr(const std::vector<std::string>& args) {
  ProcessResult result;
  int pipe_fds[2];
  if (pipe2(pipe_fds, O_CLOEXEC) != 0) {
    result.error = std::string("pipe: ") + std::strerror(errno);
    return result;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDERR_FILENO);

  // posix_spawn takes char* const argv[]: mutable copies rather than a const_cast.
  std::vector<std::string> owned(args);
  std::vector<char*> argv;
  argv.reserve(owned.size() + 1);
  for (std::string& a : owned) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (rc != 0) {
    close(pipe_fds[0]);
    result.error = "cannot run " + args[0] + ": " + std::strerror(rc);
    return result;
  }
  result.started = true;

  std::array<char, 4096> buffer{};
  for (;;) {
    const ssize_t n = read(pipe_fds[0], buffer.data(), buffer.size());
    if (n > 0) {
      result.stderr_text.append(buffer.data(), static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  close(pipe_fds[0]);

  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

std::string trimmed(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r' || text.back() == ' '))
    text.pop_back();
  return text;
}

}  // namespace

std::string run_report_script() { return find_resource("plots/run_report.py"); }

namespace detail {

ReportResult launch_report_script(const std::string& script_name, const std::string& dir,
                                  const std::string& html_name,
                                  const std::string& prefix) noexcept {
  ReportResult report;
  std::string script = script_name;
  try {
    const ResourceLookup found = locate_resource(script_name);
    if (!found) {
      report.message = prefix + ": the plotting script is missing: " + found.error;
      return report;
    }
    script = found.path;
    // An earlier report would read as this one's if the script fails or writes none.
    const std::filesystem::path html = std::filesystem::path(dir) / html_name;
    std::error_code ec;
    std::filesystem::remove(html, ec);
    if (ec) {
      report.message =
          prefix + ": cannot remove the earlier " + html.string() + " (" + ec.message() + ")";
      return report;
    }
    const ProcessResult run = run_capturing_stderr({SDRE_SYSTEM_PYTHON, script, dir});
    report.message = trimmed(run.stderr_text);
    if (!run.started) {
      report.message = prefix + ": " + run.error;
      return report;
    }
    if (run.exit_code != 0) {
      if (report.message.empty()) {
        report.message =
            run.signal != 0
                ? prefix + ": " + script + " was killed by signal " + std::to_string(run.signal)
                : prefix + ": " + script + " exited with code " + std::to_string(run.exit_code);
      }
      return report;
    }
    if (!std::filesystem::is_regular_file(html, ec)) {
      report.message = prefix + ": " + script + " succeeded but wrote no " + html.string();
      return report;
    }
    report.ok = true;
    report.html_path = html.string();
  } catch (...) {  // only allocation can throw here: still a status
    report = ReportResult{};
    try {
      report.message = prefix + ": out of memory while running " + script;
    } catch (...) {
    }
  }
  return report;
}

}  // namespace detail

ReportResult write_run_report(const std::string& run_dir) {
  return detail::launch_report_script("plots/run_report.py", run_dir, "report.html", "report");
}

std::string html_escape(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      case '\'':
        out += "&#39;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

}  // namespace sdre
