#include "experiments/experiment_runner.hpp"

#include <sched.h>

#include <chrono>
#include <cstdio>
#include <limits>
#include <optional>
#include <utility>

#include "analysis/certificate.hpp"
#include "core/controller.hpp"
#include "solvers/hold_propagator.hpp"

namespace sdre {

std::string to_string(RunStatus status) {
  switch (status) {
    case RunStatus::kComplete:
      return "complete";
    case RunStatus::kFailed:
      return "failed";
    case RunStatus::kInterrupted:
      return "interrupted";
  }
  return "unknown";
}

ExperimentSetup make_experiment_setup(const ExperimentConfig& config) {
  ArmModel arm(config.arm.parameters);
  OperatingPoint op = solve_file_operating_point(config.arm, arm);
  BilinearModel model = bilinear_approximation(arm, op);
  std::unique_ptr<Plant> plant;
  switch (config.plant.model) {
    case PlantModel::kNonlinear:
      plant = std::make_unique<NonlinearArmPlant>(arm, op, config.plant.coriolis);
      break;
    case PlantModel::kBilinear:
      plant = std::make_unique<BilinearPlant>(model, false);
      break;
    case PlantModel::kLinear:
      plant = std::make_unique<BilinearPlant>(model, true);
      break;
  }
  return {std::move(arm), std::move(op), std::move(model), std::move(plant)};
}

namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

std::unique_ptr<Controller> make_controller(const ExperimentSetup& setup,
                                            const ControllerConfig& c) {
  if (c.kind == ControllerKind::kLqr) {
    return std::make_unique<LqrController>(setup.model, c.Q, c.R, c.backend);
  }
  SdreControllerSettings settings;
  settings.on_failure = c.on_failure == FailurePolicyName::kHoldLastGain
                            ? FailurePolicy::kHoldLastGain
                            : FailurePolicy::kLqrGain;
  settings.warm_start = c.warm_start == WarmStartName::kExtrapolated ? WarmStart::kExtrapolated
                        : c.warm_start == WarmStartName::kPrevious   ? WarmStart::kPrevious
                                                                     : WarmStart::kNone;
  settings.extrapolation_degree = c.extrapolation_degree;
  return std::make_unique<SdreController>(setup.model, c.Q, c.R, c.backend, settings);
}

}  // namespace

ControllerRun run_controller(const ExperimentConfig& config, const ExperimentSetup& setup,
                             const ControllerConfig& controller_config, const RunOptions& options) {
  ControllerRun run;
  run.config = controller_config;
  const ArmModel& arm = setup.arm;
  const OperatingPoint& op = setup.op;
  const Plant& plant = *setup.plant;
  const int nj = arm.joints();
  const int n = plant.state_size();
  const int m = plant.input_size();
  run.trajectory.joints = nj;
  run.trajectory.tendons = m;

  std::unique_ptr<Controller> controller;
  try {
    controller = make_controller(setup, controller_config);
  } catch (const ControllerSetupError& e) {
    run.status = RunStatus::kFailed;
    run.reason = e.what();
    return run;
  }

  // The plant's rhs with the held input; switching surfaces for the nonlinear arm's kinks.
  Eigen::VectorXd u_held = Eigen::VectorXd::Zero(m);
  const std::unique_ptr<PlantWorkspace> plant_workspace = plant.make_workspace();
  OdeFunctions functions;
  functions.rhs = [&](double, const OdeFunctions::ConstVector& x, OdeFunctions::Vector xdot) {
    plant.rhs(x, u_held, xdot, *plant_workspace);
  };
  OdeIntegratorSettings integrator_settings = config.plant.integrator;
  if (plant.has_jacobian()) {
    functions.jacobian = [&](double, const OdeFunctions::ConstVector& x, OdeFunctions::Matrix j) {
      plant.jacobian(x, u_held, j);
    };
    integrator_settings.analytic_jacobian = true;
  }
  if (config.plant.switching && plant.switching_count() > 0) {
    functions.switching_count = plant.switching_count();
    functions.switching = [&](double, const OdeFunctions::ConstVector& x, OdeFunctions::Vector g) {
      plant.switching(x, u_held, g);
    };
  }
  const bool exact = config.plant.exact_hold && plant.affine_under_hold();
  // CVODE only where it integrates: the exact hold needs none of it (0.04 ms of a 1 s run).
  std::optional<OdeIntegrator> integrator;
  if (!exact) integrator.emplace(n, std::move(functions), integrator_settings);
  HoldPropagator propagator(n);
  Eigen::MatrixXd hold_matrix(n, n);
  Eigen::VectorXd hold_offset(n);

  const ScenarioConfig& s = config.scenario;
  Eigen::VectorXd x(n);
  x << s.q_initial - s.q_target, s.qdot_initial;
  const auto steps = static_cast<long>(std::llround(s.duration / s.sample_time));
  run.trajectory.samples.reserve(static_cast<std::size_t>(steps + 1), n, m, m);
  ControlSample control;
  std::unique_ptr<CertificateEvaluator> certificate;
  if (options.certificate) {
    certificate = std::make_unique<CertificateEvaluator>(
        setup.model, controller_config.Q, controller_config.R, controller_config.backend);
    run.trajectory.has_certificate = true;
  }
  std::optional<TrajectoryCsvStream> csv;  // formats the samples on another CPU as they come
  if (!options.csv_path.empty()) csv.emplace(run.trajectory, options.csv_path);
  Eigen::VectorXd xdot_plant(n);
  // Reused from sample to sample: after its first sample the loop allocates nothing (but in
  // CVODE's difference-quotient Jacobian, and in the certificate's evaluators when it is on).
  TrajectorySample sample;
  TendonState tendons;
  Eigen::VectorXd q(nj), theta(m);
  const auto start = Clock::now();
  // Each phase is timed from the end of the one before (one clock read a phase, not two: a read
  // is 25 ns here, and the loop has three phases a sample).
  auto mark = start;
  const auto lap = [&mark](double& total) {
    const auto now = Clock::now();
    total += std::chrono::duration<double>(now - mark).count();
    mark = now;
  };
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * s.sample_time;
    controller->compute(x, control);
    lap(run.timing.solve_s);
    if (control.fallback && run.first_fallback.empty()) {
      run.first_fallback = "t = " + std::to_string(t) + " s: " + control.detail;
    }

    static_cast<TrajectoryScalars&>(sample) = TrajectoryScalars{};
    sample.t = t;
    sample.x = x;
    sample.u = control.u;
    q = op.q + x.head(nj);
    theta = op.theta + control.u;
    arm.tendon_state(q, theta, tendons);
    sample.elongation = tendons.elongation;
    sample.tension = tendons.tension;
    for (std::size_t i = 0; i < tendons.regime.size(); ++i) {
      // Slack: no tension, whichever part of the curve gives it (l <= 0, the polynomial's dip
      // near 0, or the end-slope line below a fit from fit_min > 0, which is also out of range).
      sample.slack_tendons += tendons.tension(static_cast<Eigen::Index>(i)) == 0.0;
      const TendonRegime regime = tendons.regime[i];
      sample.out_of_range_tendons +=
          regime == TendonRegime::kBelowRange || regime == TendonRegime::kAboveRange;
    }
    sample.lyapunov = control.lyapunov;
    sample.solve_us = control.solve_seconds * 1e6;
    sample.residual = control.residual;
    sample.iterations = control.iterations;
    sample.fallback = control.fallback;
    if (certificate) {
      plant.rhs(x, control.u, xdot_plant, *plant_workspace);
      if (controller_config.kind == ControllerKind::kLqr) {
        const CertificatePoint point =
            fixed_gain_certificate(setup.model, controller->X(), controller->K(), x);
        sample.xdx = point.xDx;
        sample.lambda_max = point.lambda_max;
        sample.vdot = 2.0 * x.dot(controller->X() * xdot_plant);
      } else if (!control.fallback) {
        const CertificatePoint point =
            certificate->from_solution(x, controller->X(), controller->K());
        sample.xdx = point.ok() ? point.xDx : std::numeric_limits<double>::quiet_NaN();
        sample.lambda_max =
            point.ok() ? point.lambda_max : std::numeric_limits<double>::quiet_NaN();
        sample.vdot = certificate->lyapunov_rate(x, controller->X(), xdot_plant);
      } else {  // a held or LQR gain is not X(x): Theorem 2.1 says nothing there
        sample.xdx = sample.lambda_max = sample.vdot = std::numeric_limits<double>::quiet_NaN();
      }
    }
    run.trajectory.samples.push_back(sample);
    if (csv) csv->publish(run.trajectory.samples.size());
    lap(run.timing.record_s);

    if (options.check) {
      std::string why = options.check(sample);
      if (!why.empty()) {
        run.status = RunStatus::kFailed;
        run.reason = std::move(why);
        break;
      }
      mark = Clock::now();  // the caller's check is none of the loop's phases
    }
    if (k == steps) break;
    if (options.stop != nullptr && options.stop->load()) {
      run.status = RunStatus::kInterrupted;
      run.reason = "interrupted at t = " + std::to_string(t) + " s";
      break;
    }
    u_held = control.u;
    std::string failure, detail;
    if (exact) {
      plant.hold_dynamics(u_held, hold_matrix, hold_offset);
      propagator.advance(hold_matrix, hold_offset, s.sample_time, x);
      if (!x.allFinite()) failure = "the state became non-finite";
    } else {
      const OdeAdvanceResult advanced = integrator->advance(t, t + s.sample_time, x);
      if (!advanced.ok()) {
        failure = "the integrator failed";
        detail = " (reached t = " + std::to_string(advanced.t_reached) + " s): " + advanced.message;
      }
    }
    lap(run.timing.integrate_s);
    if (!failure.empty()) {
      run.status = RunStatus::kFailed;
      run.reason =
          failure + " in the sample interval starting at t = " + std::to_string(t) + " s" + detail;
      break;
    }
    if (options.progress && k % 50 == 0) {
      std::fprintf(stderr, "\r  %-12s t = %.3f / %.3f s", controller_config.name.c_str(), t,
                   s.duration);
    }
  }
  if (options.progress) std::fprintf(stderr, "\r%60s\r", "");
  run.timing.total_s = seconds_since(start);
  run.timing.cpu = sched_getcpu();
  if (integrator) run.integrator = integrator->statistics();
  run.metrics = compute_run_metrics(run.trajectory, s.settling_band);
  // "Stays within the band after t" is unknown past where a failed or interrupted run stopped.
  if (run.status != RunStatus::kComplete) run.metrics.settling_time_s.reset();
  run.solver = compute_solver_statistics(run.trajectory);
  if (csv) {
    csv->finish();
    run.csv_written = true;
  }
  return run;
}

}  // namespace sdre
