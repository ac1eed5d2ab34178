#include "analysis/trajectory.hpp"

#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <system_error>

namespace sdre {

namespace {
void append_double(std::string& out, double value) {
  char buffer[32];
  // Shortest representation that round-trips.
  const auto result = std::to_chars(buffer, buffer + sizeof(buffer), value);
  out.append(buffer, result.ptr);
}

void append_columns(std::string& out, const char* name, int count) {
  for (int i = 1; i <= count; ++i) out += std::string(",") + name + "_" + std::to_string(i);
}
}  // namespace

std::string Trajectory::csv() const {
  std::string out = "t";
  append_columns(out, "dq", joints);
  append_columns(out, "dqdot", joints);
  append_columns(out, "u", tendons);
  append_columns(out, "l", tendons);
  append_columns(out, "tension", tendons);
  out += ",V,solve_us,fallback,residual,iterations";
  out += has_certificate ? ",Vdot,xDx,lambda_max\n" : "\n";
  out.reserve(out.size() +
              samples.size() * static_cast<std::size_t>(24 * (2 * joints + 3 * tendons + 6)));
  for (const TrajectorySample& s : samples) {
    append_double(out, s.t);
    for (const Eigen::VectorXd* v : {&s.x, &s.u, &s.elongation, &s.tension}) {
      for (Eigen::Index i = 0; i < v->size(); ++i) {
        out += ',';
        append_double(out, (*v)[i]);
      }
    }
    for (double value : {s.lyapunov, s.solve_us}) {
      out += ',';
      append_double(out, value);
    }
    out += s.fallback ? ",1," : ",0,";
    append_double(out, s.residual);
    out += ',' + std::to_string(s.iterations);
    if (has_certificate) {
      for (double value : {s.vdot, s.xdx, s.lambda_max}) {
        out += ',';
        append_double(out, value);
      }
    }
    out += '\n';
  }
  return out;
}

void write_file_atomically(const std::string& path, const std::string& text) {
  const std::filesystem::path target(path);
  const std::filesystem::path temporary = target.string() + ".tmp";
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    if (!out) {
      throw std::runtime_error(path + ": cannot be written (" + std::strerror(errno) + ")");
    }
    out << text;
    out.flush();
    if (!out) throw std::runtime_error(path + ": write failed (disk full?)");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec) throw std::runtime_error(path + ": cannot be written (" + ec.message() + ")");
}

}  // namespace sdre
