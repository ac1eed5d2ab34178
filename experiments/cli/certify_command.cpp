// `sdre certify EXPERIMENT.yaml --state "x1,...,xn" [--json]`: Theorem 2.1 at one state.
// `sdre certify EXPERIMENT.yaml --out DIR`: along the experiment's motions and over the box of its
// `certificate:` section; DIR/certificate.json and DIR/certificate.html.
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <charconv>
#include <cmath>
#include <functional>
#include <iostream>
#include <limits>
#include <memory>
#include <numeric>
#include <set>
#include <sstream>

#include "analysis/certificate.hpp"
#include "analysis/certificate_report.hpp"
#include "analysis/region_certificate.hpp"
#include "analysis/trajectory.hpp"
#include "experiments/cli/commands.hpp"
#include "experiments/cli/program.hpp"
#include "experiments/experiment_runner.hpp"
#include "experiments/json_io.hpp"
#include "experiments/run_outputs.hpp"
#include "sdre/version.hpp"
#include "solvers/box_search.hpp"
#include "solvers/library_versions.hpp"
#include "solvers/lmi_margin.hpp"

namespace sdre::cli {

namespace {

struct CertifyOptions {
  std::string experiment;
  std::string state;
  std::string out;
  bool json = false;
  bool force = false;
};

const ControllerConfig& certified_controller(const ExperimentConfig& config) {
  const std::string wanted = config.certificate.controller;
  for (const auto& c : config.controllers) {
    if (c.kind == ControllerKind::kSdre && (wanted.empty() || c.name == wanted)) return c;
  }
  throw std::invalid_argument(config.path + ": no SDRE controller to certify (key 'controllers')");
}

Eigen::VectorXd parse_state(const std::string& text, int n) {
  // getline drops what follows a last comma: "0,0,0,0," would read as four numbers.
  if (!text.empty() && text.back() == ',')
    throw std::invalid_argument("--state: '" + text + "' ends with a comma; expected " +
                                std::to_string(n) + " comma-separated numbers");
  std::vector<double> values;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    // Decimal only (std::stod read "0x10" as 16), blanks around it allowed; a subnormal such as
    // 1e-320 is a number (stod's out_of_range called it "not a number").
    const std::size_t first = item.find_first_not_of(" \t");
    const std::size_t last = item.find_last_not_of(" \t");
    const char* begin = item.data() + (first == std::string::npos ? item.size() : first);
    const char* end = item.data() + (last == std::string::npos ? item.size() : last + 1);
    if (begin < end && *begin == '+' && end - begin > 1 && begin[1] != '-')
      ++begin;  // from_chars takes no leading '+' ("+-0.1" stays refused)
    double value = 0.0;
    const auto [stop, error] = std::from_chars(begin, end, value, std::chars_format::general);
    if (begin == end || stop != end || error == std::errc::invalid_argument)
      throw std::invalid_argument("--state: '" + item + "' is not a number");
    if (error == std::errc::result_out_of_range)
      throw std::invalid_argument("--state: '" + item +
                                  "' is outside the range of doubles (overflow or underflow)");
    if (!std::isfinite(value)) throw std::invalid_argument("--state: entries must be finite");
    values.push_back(value);
  }
  if (static_cast<int>(values.size()) != n) {
    throw std::invalid_argument("--state: expected " + std::to_string(n) +
                                " comma-separated numbers x = [Δq; Δq'] in rad and rad/s, got " +
                                std::to_string(values.size()));
  }
  return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
}

nlohmann::json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
}

double grid_max(const std::vector<double>& values) {
  double best = -std::numeric_limits<double>::infinity();
  for (double v : values) {
    if (std::isfinite(v)) best = std::max(best, v);
  }
  return best;
}

void certify_state(const ExperimentConfig& config, const CertifyOptions& options) {
  const ExperimentSetup setup = make_experiment_setup(config);
  const ControllerConfig& controller = certified_controller(config);
  CertificateEvaluator evaluator(setup.model, controller.Q, controller.R, controller.backend);
  const Eigen::VectorXd x = parse_state(options.state, setup.model.state_size());
  const CertificatePoint p = evaluator.at(x);
  if (!p.ok()) throw CommandFailure("no certificate at this state: " + p.detail);
  const LmiMarginResult margin = lmi_negativity_margin(p.DeltaX);
  if (options.json) {
    const nlohmann::json out = {{"controller", controller.name},
                                {"x", vector_to_json(x)},
                                {"xdot", vector_to_json(p.xdot)},
                                {"X", matrix_to_json(p.X)},
                                {"Xdot", matrix_to_json(p.Xdot)},
                                {"DeltaX", matrix_to_json(p.DeltaX)},
                                {"V", p.V},
                                {"lambda_max", p.lambda_max},
                                {"xDx", p.xDx},
                                {"ipopt_margin", number_or_null(margin.margin)},
                                {"ipopt_status", margin.status},
                                {"lmi_feasible", margin.feasible},
                                {"lambda_max_rounding", p.lambda_rounding},
                                {"xDx_rounding", p.decrease_rounding}};
    std::cout << out.dump(2) << "\n";
    return;
  }
  const Eigen::IOFormat fmt(6, 0, "  ", "\n", "    [", "]");
  std::cout << "controller " << controller.name << " (" << controller.backend
            << ") at x = " << x.transpose() << "\n";
  std::cout << "X(x) =\n"
            << p.X.format(fmt) << "\nXdot (along the model's closed loop) =\n"
            << p.Xdot.format(fmt) << "\nDeltaX (eq. 2) =\n"
            << p.DeltaX.format(fmt) << "\n";
  // A sign within what rounding can do is not decided (CertificatePoint::kSignTolerance).
  std::ostringstream undecided_decrease, undecided_lambda;
  undecided_decrease << "  (within rounding of 0, +-" << p.decrease_rounding << ": not decided)";
  undecided_lambda << "  (within rounding of 0, +-" << p.lambda_rounding
                   << ": eq. 5 is not decided)";
  std::cout << "V = x'Xx = " << p.V << "\nx'DeltaX x = " << p.xDx
            << (p.decreases()                 ? "  (V decreases)"
                : p.xDx > p.decrease_rounding ? "  (V does not decrease)"
                                              : undecided_decrease.str())
            << "\nlambda_max(DeltaX) = " << p.lambda_max
            << (p.delta_x_negative()       ? "  (DeltaX < 0: eq. 5 holds)"
                : p.delta_x_not_negative() ? "  (DeltaX is not negative definite: eq. 5 fails)"
                                           : undecided_lambda.str())
            << "\nIpopt LMI margin t* = " << margin.margin << " (" << margin.status
            << "): " << (margin.feasible ? "feasible" : "infeasible") << "\n";
}

// The grid's worst points seed an Ipopt multistart in coordinates scaled to [0, 1] per axis.
struct SearchOutcome {
  double value = -std::numeric_limits<double>::infinity();
  Eigen::VectorXd state;
  std::string status = "not run";
  double kkt_error = std::numeric_limits<double>::quiet_NaN();
  int starts = 0;
  std::vector<Eigen::VectorXd> start_states;  // where the starts were, as states
};

SearchOutcome search_worst(const RegionMap& map, const std::vector<double>& grid_values, int starts,
                           int n, const std::function<double(const Eigen::VectorXd&)>& f) {
  SearchOutcome outcome;
  const std::size_t k = map.axes.size();
  std::vector<std::size_t> order(grid_values.size());
  std::iota(order.begin(), order.end(), 0);
  std::erase_if(order, [&](std::size_t i) { return !std::isfinite(grid_values[i]); });
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return grid_values[a] > grid_values[b]; });
  if (order.empty() || starts <= 0) return outcome;
  auto to_state = [&](const Eigen::Ref<const Eigen::VectorXd>& s) {
    Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
    for (std::size_t a = 0; a < k; ++a) {
      x[map.axes[a].index] = map.axes[a].lower + s[static_cast<Eigen::Index>(a)] *
                                                     (map.axes[a].upper - map.axes[a].lower);
    }
    return x;
  };
  // The worst grid points, each at least two cells from every one taken (in some axis): the
  // plain worst 8 sat side by side at one corner of the paper's box, one start eight times
  // (review). Where too few are that far apart, the nearest of the rest fill up.
  auto cells = [&](std::size_t flat) {
    std::vector<long> index(k);
    for (std::size_t a = k; a-- > 0;) {
      const std::size_t count = map.axis_values[a].size();
      index[a] = static_cast<long>(flat % count);
      flat /= count;
    }
    return index;
  };
  std::vector<std::size_t> chosen;
  std::vector<std::vector<long>> chosen_cells;
  for (std::size_t i = 0; i < order.size() && static_cast<int>(chosen.size()) < starts; ++i) {
    const std::vector<long> c = cells(order[i]);
    const bool apart = std::all_of(chosen_cells.begin(), chosen_cells.end(), [&](const auto& o) {
      for (std::size_t a = 0; a < k; ++a)
        if (std::abs(c[a] - o[a]) >= 2) return true;
      return false;
    });
    if (!apart) continue;
    chosen.push_back(order[i]);
    chosen_cells.push_back(c);
  }
  for (std::size_t i = 0; i < order.size() && static_cast<int>(chosen.size()) < starts; ++i) {
    if (std::find(chosen.begin(), chosen.end(), order[i]) == chosen.end())
      chosen.push_back(order[i]);
  }
  std::vector<Eigen::VectorXd> seeds;
  for (const std::size_t flat : chosen) {
    const Eigen::VectorXd x = map.state(flat, n);
    outcome.start_states.push_back(x);
    Eigen::VectorXd s(static_cast<Eigen::Index>(k));
    for (std::size_t a = 0; a < k; ++a) {
      // Clamped: the division can round a grid end to 1 + 2^-52, outside the search's box.
      s[static_cast<Eigen::Index>(a)] = std::clamp(
          (x[map.axes[a].index] - map.axes[a].lower) / (map.axes[a].upper - map.axes[a].lower), 0.0,
          1.0);
    }
    seeds.push_back(s);
  }
  const Eigen::VectorXd lower = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(k));
  const Eigen::VectorXd upper = Eigen::VectorXd::Ones(static_cast<Eigen::Index>(k));
  const BoxSearchResult result =
      maximize_over_box([&](const Eigen::Ref<const Eigen::VectorXd>& s) { return f(to_state(s)); },
                        nullptr, lower, upper, seeds);
  outcome.starts = static_cast<int>(seeds.size());
  outcome.status = result.status;
  outcome.kkt_error = result.kkt_error;
  if (result.best_start >= 0) {
    outcome.value = result.best_value;
    outcome.state = to_state(result.best_x);
  }
  return outcome;
}

nlohmann::json named(const ExperimentConfig& config, const Eigen::VectorXd& x) {
  if (x.size() == 0) return nullptr;  // no point found (e.g. no grid point could be solved)
  nlohmann::json out = nlohmann::json::array();
  for (const RegionAxis& axis : config.certificate.axes) out.push_back(x[axis.index] / axis.to_si);
  return out;
}

void certify_out(const ExperimentConfig& config, const CertifyOptions& options) {
  if (!config.certificate.present) {
    throw std::invalid_argument(
        config.path + ": --out needs a 'certificate:' section (region, grid, multistart)");
  }
  prepare_output_directory(options.out, options.force);
  const ExperimentSetup setup = make_experiment_setup(config);
  const int n = setup.model.state_size();
  const ControllerConfig& controller = certified_controller(config);

  // Along the motions of every controller of the experiment.
  RunOptions run_options;
  run_options.certificate = true;
  nlohmann::json trajectories = nlohmann::json::object();
  std::string status = "complete", reason;
  for (const ControllerConfig& c : config.controllers) {
    const ControllerRun run = run_controller(config, setup, c, run_options);
    if (run.status != RunStatus::kComplete && status == "complete") {
      status = to_string(run.status);
      reason = c.name + ": " + run.reason;
    }
    nlohmann::json t = nlohmann::json::array(), v = t, vdot = t, xdx = t, lambda = t;
    nlohmann::json paths = nlohmann::json::array();
    for (std::size_t a = 0; a < config.certificate.axes.size(); ++a)
      paths.push_back(nlohmann::json::array());
    for (const TrajectorySampleView& s : run.trajectory.samples) {
      t.push_back(s.t);
      v.push_back(s.lyapunov);
      vdot.push_back(number_or_null(s.vdot));
      xdx.push_back(number_or_null(s.xdx));
      lambda.push_back(number_or_null(s.lambda_max));
      for (std::size_t a = 0; a < config.certificate.axes.size(); ++a) {
        const RegionAxis& axis = config.certificate.axes[a];
        paths[a].push_back(s.x[axis.index] / axis.to_si);
      }
    }
    trajectories[c.name] = {
        {"t", t}, {"V", v}, {"Vdot", vdot}, {"xDx", xdx}, {"lambda_max", lambda}, {"named", paths}};
  }

  // Over the box.
  CertificateEvaluator evaluator(setup.model, controller.Q, controller.R, controller.backend);
  std::vector<RegionAxisSpec> specs;
  std::vector<int> indices;
  for (std::size_t a = 0; a < config.certificate.axes.size(); ++a) {
    const RegionAxis& axis = config.certificate.axes[a];
    specs.push_back(
        {axis.index, axis.lower * axis.to_si, axis.upper * axis.to_si, config.certificate.grid[a]});
    indices.push_back(axis.index);
  }
  const RegionMap map = evaluate_region(evaluator, specs);
  std::vector<std::string> names;
  for (int i = 0; i < n; ++i) {
    const int nj = n / 2;
    names.push_back(i < nj ? "dq_" + std::to_string(i + 1) : "dqdot_" + std::to_string(i - nj + 1));
  }
  const MapExactness exactness = map_exactness(setup.model, indices, names);

  // Worst cases by Ipopt multistart from the grid's worst points (an unsolvable state ends its
  // start).
  const auto lambda_at = [&](const Eigen::VectorXd& x) {
    const CertificatePoint p = evaluator.at(x);
    if (!p.ok()) throw std::runtime_error(p.detail);
    return p.lambda_max;
  };
  const auto rayleigh_at = [&](const Eigen::VectorXd& x) {
    const CertificatePoint p = evaluator.at(x);
    if (!p.ok()) throw std::runtime_error(p.detail);
    const double xx = x.squaredNorm();
    return xx > 0 ? p.xDx / xx : -std::numeric_limits<double>::infinity();
  };
  std::vector<double> rayleigh_grid(map.size(), std::numeric_limits<double>::quiet_NaN());
  for (std::size_t i = 0; i < map.size(); ++i) {
    const Eigen::VectorXd x = map.state(i, n);
    if (std::isfinite(map.normalised_decrease[i]) && x.squaredNorm() > 0) {
      rayleigh_grid[i] = map.normalised_decrease[i] * map.lyapunov[i] / x.squaredNorm();
    }
  }
  const int starts = config.certificate.multistart;
  const SearchOutcome worst_lambda = search_worst(map, map.lambda_max, starts, n, lambda_at);
  const SearchOutcome worst_rayleigh = search_worst(map, rayleigh_grid, starts, n, rayleigh_at);
  const bool search_improved = worst_lambda.value > map.worst_lambda_max;
  const double worst_value = search_improved ? worst_lambda.value : map.worst_lambda_max;
  const Eigen::VectorXd worst_state = search_improved ? worst_lambda.state : map.worst_lambda_state;
  // What rounding can do at the worst points (CertificatePoint::kSignTolerance): the report's
  // verdicts decide signs with it, as the fractions do.
  auto rounding_at = [&](const Eigen::VectorXd& x, bool relative_decrease) {
    if (x.size() == 0) return std::numeric_limits<double>::quiet_NaN();
    const CertificatePoint p = evaluator.at(x);
    if (!p.ok()) return std::numeric_limits<double>::quiet_NaN();
    return relative_decrease ? (p.V > 0.0 ? p.decrease_rounding / p.V : 0.0) : p.lambda_rounding;
  };
  const double worst_lambda_rounding = rounding_at(worst_state, false);
  const double worst_decrease_rounding = rounding_at(map.worst_decrease_state, true);

  // The initial state of the experiment, its V and whether it lies inside the estimated level.
  Eigen::VectorXd x0(n);
  x0 << config.scenario.q_initial - config.scenario.q_target, config.scenario.qdot_initial;
  const CertificatePoint at_start = evaluator.at(x0);

  nlohmann::json axes = nlohmann::json::array(), labels = axes, bounds = axes, states = axes,
                 grid = axes;
  for (std::size_t a = 0; a < config.certificate.axes.size(); ++a) {
    const RegionAxis& axis = config.certificate.axes[a];
    nlohmann::json values = nlohmann::json::array();
    for (double v : map.axis_values[a]) values.push_back(v / axis.to_si);
    axes.push_back(values);
    labels.push_back(axis.label);
    bounds.push_back({axis.lower, axis.upper});
    states.push_back(axis.state);
    grid.push_back(config.certificate.grid[a]);
  }
  // Grids as nested lists, one level an axis, the last axis innermost (RegionMap::state's
  // order). They were flat beyond 2 axes, which the report refused: a box that names every
  // state of the paper's arm got no report (review).
  const std::function<nlohmann::json(const std::vector<double>&, std::size_t, std::size_t)> nest =
      [&](const std::vector<double>& flat, std::size_t axis, std::size_t offset) {
        nlohmann::json out = nlohmann::json::array();
        std::size_t stride = 1;
        for (std::size_t a = axis + 1; a < map.axes.size(); ++a)
          stride *= map.axis_values[a].size();
        for (std::size_t i = 0; i < map.axis_values[axis].size(); ++i) {
          const std::size_t at = offset + i * stride;
          out.push_back(axis + 1 == map.axes.size() ? number_or_null(flat[at])
                                                    : nest(flat, axis + 1, at));
        }
        return out;
      };
  auto shaped = [&](const std::vector<double>& flat) { return nest(flat, 0, 0); };
  std::ostringstream grid_text, resolution;
  for (std::size_t a = 0; a < map.axes.size(); ++a)
    grid_text << (a ? " × " : "") << config.certificate.grid[a];
  grid_text << " grid over the box";
  // The level and the decay map are of the whole state space only if the box names every state;
  // a verdict about the initial state needs it in the box, on its slice.
  std::set<int> named_states;
  for (const RegionAxisSpec& axis : map.axes) named_states.insert(axis.index);
  const bool spans_state = static_cast<int>(named_states.size()) == n;
  resolution << grid_text.str() << " and " << map.roa_rays
             << " rays from the origin to the boundary points of a finer grid ("
             << map.roa_ray_steps << " steps each, the first violation bisected)"
             << (spans_state ? "" : "; the other states at zero");
  bool initial_state_in_box = true;
  for (int i = 0; i < n; ++i) {
    const auto axis = std::find_if(map.axes.begin(), map.axes.end(),
                                   [&](const RegionAxisSpec& a) { return a.index == i; });
    initial_state_in_box =
        initial_state_in_box &&
        (axis == map.axes.end() ? x0[i] == 0.0 : axis->lower <= x0[i] && x0[i] <= axis->upper);
  }

  nlohmann::json versions = library_versions();
  versions["sdre"] = kVersion;
  const nlohmann::json certificate = {
      {"status", status},
      {"reason", reason},
      {"experiment", config.resolved},
      {"versions", versions},
      {"git_revision", kGitRevision},
      {"controller", controller.name},
      {"backend", controller.backend},
      {"Q", matrix_to_json(controller.Q)},
      {"R", matrix_to_json(controller.R)},
      {"region",
       {{"states", states},
        {"labels", labels},
        {"bounds", bounds},
        {"grid", grid},
        {"axes", axes},
        {"lambda_max", shaped(map.lambda_max)},
        {"normalised_decrease", shaped(map.normalised_decrease)},
        {"exact", exactness.exact},
        {"exact_reason", exactness.reason},
        {"worst_lambda_max", worst_value},
        {"worst_lambda_rounding", number_or_null(worst_lambda_rounding)},
        {"worst_state", vector_to_json(worst_state)},
        {"worst_state_named", named(config, worst_state)},
        {"worst_search",
         {{"method",
           "grid + Ipopt multistart (" + std::to_string(worst_lambda.starts) +
               " starts from the grid's worst points, two cells apart where they can be)"},
          {"starts_named",
           [&] {
             nlohmann::json starts_named = nlohmann::json::array();
             for (const Eigen::VectorXd& x : worst_lambda.start_states)
               starts_named.push_back(named(config, x));
             return starts_named;
           }()},
          {"status", worst_lambda.status},
          {"kkt_error", number_or_null(worst_lambda.kkt_error)},
          {"improved_on_grid_by",
           search_improved ? worst_lambda.value - map.worst_lambda_max : 0.0}}},
        {"worst_decrease", number_or_null(map.worst_decrease)},
        {"worst_decrease_rounding", number_or_null(worst_decrease_rounding)},
        {"worst_decrease_state_named", map.worst_decrease_state.size()
                                           ? named(config, map.worst_decrease_state)
                                           : nlohmann::json(nullptr)},
        {"worst_xDx_over_xx",
         number_or_null(std::max(worst_rayleigh.value, grid_max(rayleigh_grid)))},
        {"worst_xDx_over_xx_search",
         {{"status", worst_rayleigh.status},
          {"kkt_error", number_or_null(worst_rayleigh.kkt_error)}}},
        {"certified_fraction", map.certified_fraction},
        {"decrease_fraction", map.decrease_fraction},
        {"roa_level", map.roa_level ? nlohmann::json(*map.roa_level) : nlohmann::json(nullptr)},
        {"roa_limited_by", map.roa_limited_by},
        {"spans_state", spans_state},
        {"initial_state_in_box", initial_state_in_box},
        {"roa_resolution", resolution.str()},
        {"initial_state_V", at_start.ok() ? nlohmann::json(at_start.V) : nlohmann::json(nullptr)},
        {"initial_state_named", named(config, x0)}}},
      {"well_posedness",
       {{"min_closed_loop_margin", number_or_null(map.min_closed_loop_margin)},
        {"max_x_condition", number_or_null(map.max_x_condition)},
        {"unsolved_points", map.unsolved}}},
      {"trajectories", trajectories},
      {"caveats",
       {"The certificate is for the " + std::string("bilinear model (eq. 37)") + ": along the " +
            to_string(config.plant.model) +
            " plant, Vdot (what happens) and xᵀΔXx (what the model predicts) differ by the "
            "modelling error.",
        "Theorem 2.1 is for continuous feedback; the loop holds u for one sample (zero-order "
        "hold).",
        "The region results are sampled on a grid and searched locally (Ipopt multistart): a "
        "search that "
        "finds no violation supports the certificate on the box, it does not prove it.",
        spans_state
            ? "The region-of-attraction level is the smallest V at a violation found by the grid "
              "and the rays: a violation between them lowers it, so it is an upper bound on the "
              "certified level, not a certified one."
            : "States not named in the box are held at zero; the region-of-attraction level is "
              "estimated on that slice."}}};
  write_file_atomically(options.out + "/certificate.json", certificate.dump(1) + "\n");
  const ReportResult report = write_certificate_report(options.out);
  std::cout << "certificate: " << controller.name << " over the " << grid_text.str() << "\n"
            << "  worst lambda_max(DeltaX) = " << worst_value << " at "
            << named(config, worst_state).dump() << "\n"
            << "  DeltaX < 0 on " << 100 * map.certified_fraction
            << " % of the grid, x'DeltaX x < 0 on " << 100 * map.decrease_fraction << " %\n"
            << "  region-of-attraction level "
            << (map.roa_level ? std::to_string(*map.roa_level) : "none")
            << ", V at the initial state " << (at_start.ok() ? std::to_string(at_start.V) : "n/a")
            << "\n"
            << "results: " << options.out << "/certificate.json\n"
            << (report.ok ? "report:  " + report.html_path
                          : "report:  not written: " + report.message)
            << "\n";
  if (status != "complete") throw CommandFailure("certificate run " + status + ": " + reason);
}

}  // namespace

void add_certify_command(CLI::App& app) {
  auto options = std::make_shared<CertifyOptions>();
  CLI::App* cmd = app.add_subcommand(
      "certify", "Check Theorem 2.1 (DeltaX(x) < 0) at a state, along motions, over a box");
  cmd->add_option("experiment", options->experiment, "Experiment file (YAML)")->required();
  auto* state = cmd->add_option("--state", options->state,
                                "x1,...,xn: one state x = [dq; dq'] in rad and rad/s");
  auto* out = cmd->add_option("--out", options->out,
                              "Output directory for certificate.json and certificate.html");
  state->excludes(out);
  cmd->add_flag("--json", options->json, "With --state: print JSON");
  cmd->add_flag("--force", options->force, "With --out: overwrite an existing output directory");
  cmd->callback([options] {
    need_plugins("the LMI margins of sdre certify (Ipopt)");
    const ExperimentConfig config = load_experiment_file(options->experiment);
    if (!options->state.empty()) {
      certify_state(config, *options);
    } else if (!options->out.empty()) {
      certify_out(config, *options);
    } else {
      throw std::invalid_argument("certify: give --state \"x1,...,xn\" or --out DIR");
    }
  });
}

}  // namespace sdre::cli
