#pragma once
// Q/R tuning studies (`sdre tune STUDY.yaml --out DIR`): the diagonal weights of one controller
// of an experiment chosen by NLopt so that the arm settles fastest without breaking it.
//
// Decision variables. x = log10 of the diagonal weights, grouped as the study says (Q: one per
// state, one per joint — its angle and its rate share a weight — or one for all; R: one per
// input or one for all). Scaling Q and R by the same c > 0 scales X by c and leaves
// K = R⁻¹BᵀX, hence the closed loop, unchanged: that direction is removed by holding the first
// R group at its baseline value; only the others are decision variables. With a shared R the
// study is over the ratios Q_i / R.
//
// What the optimiser sees, per initial state s, from a run of the closed loop exactly as
// `sdre run` does it (same code path, same plant and integrator):
//   J_s = T̃_s + w · ITAE_s
// T̃_s is the settling time (2 % band of `sdre run`, RunMetrics::settling_time_s) refined
// between the samples: if sample k is the last one outside the band, T̃ is the time where the
// largest joint error crosses the band, linearly interpolated between t_k and t_{k+1} (so
// t_k < T̃ ≤ t_{k+1} = the sample-grid settling time); a run still outside the band at the end
// gets T̃ = duration · |e(end)|∞ / band (≥ duration, growing with the distance). T̃ is continuous
// in the weights wherever the last exit from the band stays on the same excursion; the small
// ITAE term (w = itae_weight, default 1 s per rad s²) breaks the remaining ties. Over the states,
// J = max_s J_s ("worst") or the mean ("mean"). The reported settling_time_s is the plain
// sample-grid value (aggregated the same way), the number `sdre run` prints.
//
// Constraints, from physics, over the samples with t ≥ constraints.from_time_s of every initial
// state (worst state): min tension (no slack), peak tension, motor angle range Δθ, and tendon
// elongation inside the NST's fitted range. Each becomes g ≤ 0 with g normalised (see
// TuningConstraint). The algorithms that support constraints (LN_COBYLA, GN_ISRES, AUGLAG) get
// them as true NLopt inequality constraints; for the others the optimiser sees the penalty
//   J + penalty_weight · Σ_i max(0, g_i).
// A certificate measure (fraction of samples with xᵀΔXx < 0) is not offered yet: the study was
// written before the certificate (analysis/certificate.hpp, RunOptions::certificate) landed.
//
// A failed evaluation — the controller cannot start, an SDRE solve fails at some sample (a
// fallback gain was used), the integrator fails, or the run diverges (some |Δq_j| beyond
// divergence_factor times the largest initial error; the run is abandoned there) — is recorded
// with its reason; the optimisers see J = 10 · duration and every g = 10, and the rankings (best
// point, least violating, starts of local stages) put it after every evaluation that did not
// fail. A valid run can look worse to an optimiser (a run that never settles has J up to
// duration · divergence_factor / settling_band): values that dominate every valid run kept ISRES
// from the feasible set of tune.yaml (tuning_study.cpp).
//
// Parallelism and reproducibility. NLopt calls the objective serially, so the parallelism is
// (1) the initial states of one point, run on threads at once, and (2) a stage's `starts`
// independent NLopt runs (seed + k for the k-th; local stages start from the k-th best distinct
// point so far), run on threads at once. Every evaluation is a pure function of x (each run has
// its own controller, Riccati workspace, CVODE integrator and SUNDIALS context; the setup is
// shared read-only), each NLopt run is a pure function of its start and seed, and the histories
// of a stage's runs are appended in start order: the result is the same bit for bit for any
// thread count and any timing.
#include <Eigen/Core>
#include <atomic>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analysis/trajectory.hpp"
#include "experiments/experiment_file.hpp"
#include "solvers/nlopt_optimizer.hpp"

namespace sdre {

enum class QGrouping { kPerState, kPerJoint, kShared };
enum class RGrouping { kPerInput, kShared };
enum class Aggregate { kWorst, kMean };

// One physical limit over the constraint window: value ≥ limit (lower) or value ≤ limit (upper),
// g = (limit − value) / scale or (value − limit) / scale, feasible where g ≤ 0.
struct TuningConstraint {
  std::string name;  // min_tension_N, peak_tension_N, min_motor_angle_deg, max_motor_angle_deg,
                     // min_elongation_m, max_elongation_m
  double limit = 0.0;
  bool lower = true;
  double scale = 1.0;
  // min_tension_N only: the elongation l* with f_t(l*) = limit. Its g is (l* − min l) / scale
  // with scale the fitted range's width: the tension is clipped at 0 once a tendon is slack, so
  // the elongation says how far from taut it is (same sign, continuous through slack).
  double elongation = 0.0;
};

struct TuningStage {
  NloptSettings nlopt;  // algorithm, budget per start, tolerances, seed
  int starts = 1;       // independent runs of this stage, in parallel
};

struct InitialState {
  Eigen::VectorXd q;     // q(0) [rad]
  Eigen::VectorXd qdot;  // q'(0) [rad/s]
};

struct TuningStudyConfig {
  std::string path;
  ExperimentConfig experiment;  // the study's overrides applied; scenario as for state 0
  ControllerConfig baseline;    // the tuned controller's kind, backend, policy; its Q, R
  std::vector<InitialState> initial_states;  // [0]: the experiment's own
  Aggregate aggregate = Aggregate::kWorst;
  QGrouping q_grouping = QGrouping::kPerState;
  RGrouping r_grouping = RGrouping::kShared;
  double q_log10_min = -6.0, q_log10_max = 2.0;  // bounds of every Q variable
  double r_log10_min = -3.0, r_log10_max = 3.0;  // bounds of the free R variables
  double itae_weight = 1.0;                      // w [s / (rad s²)]
  double penalty_weight = 10.0;                  // for the algorithms without constraints [s]
  double divergence_factor = 3.0;   // abandon a run once |Δq|∞ > this · |Δq(0)|∞
  double constraints_from_s = 0.0;  // constraint window: samples with t ≥ this
  std::vector<TuningConstraint> constraints;
  std::vector<TuningStage> stages;
  int threads = 0;          // 0 = std::thread::hardware_concurrency()
  nlohmann::json resolved;  // the study as run
};

// Strict YAML (every key checked, errors with file:line); see experiments/nakayama2015/tune.yaml.
TuningStudyConfig load_tuning_study(const std::string& path);

// The decision space.
int decision_size(const TuningStudyConfig& study);
Eigen::VectorXd decision_lower(const TuningStudyConfig& study);
Eigen::VectorXd decision_upper(const TuningStudyConfig& study);
// The baseline's weights in decision coordinates (log10 of the group's mean weight).
Eigen::VectorXd baseline_point(const TuningStudyConfig& study);
// The controller with the weights of x (Q and R diagonal).
ControllerConfig controller_at(const TuningStudyConfig& study, const Eigen::VectorXd& x);

struct ConstraintValue {
  std::string name;
  std::optional<double> value;  // empty when the run failed before the window
  double limit = 0.0;
  double g = 0.0;  // normalised, ≤ 0 satisfied
  bool satisfied() const { return g <= 0.0; }
};

struct StateOutcome {
  bool ok = false;
  std::string reason;
  std::optional<double> settling_time_s;  // sample grid, as `sdre run`
  double smooth_settling_s = 0.0;         // T̃
  double itae = 0.0;
  double peak_tension_N = 0.0;
  std::vector<ConstraintValue> constraints;
};

struct TuningEvaluation {
  Eigen::VectorXd x;
  Eigen::VectorXd q, r;  // the diagonals
  std::string stage;     // "baseline", or "<index>:<algorithm>"
  int start = 0;
  bool failed = false;
  bool interrupted = false;
  std::string reason;
  std::vector<StateOutcome> states;
  std::optional<double> settling_time_s;     // aggregated; empty if a state does not settle
  double objective = 0.0;                    // J
  double seen = 0.0;                         // what NLopt saw (J, or J + penalty)
  double peak_tension_N = 0.0;               // over the states
  std::vector<ConstraintValue> constraints;  // worst over the states
  bool feasible = false;
  double violation() const;  // max(0, max_i g_i)
};

// The settling time refined between samples (T̃ above).
double smooth_settling_time(const Trajectory& trajectory, double band_fraction, double duration);
// The study's constraints over a trajectory's window.
std::vector<ConstraintValue> evaluate_constraints(const TuningStudyConfig& study,
                                                  const Trajectory& trajectory);

// Evaluates points. Thread-safe: evaluate() may run on several threads at once.
class TuningEvaluator {
 public:
  explicit TuningEvaluator(const TuningStudyConfig& study);
  ~TuningEvaluator();
  TuningEvaluator(const TuningEvaluator&) = delete;
  TuningEvaluator& operator=(const TuningEvaluator&) = delete;
  // Runs every initial state (on up to `threads` threads).
  TuningEvaluation evaluate(const Eigen::VectorXd& x, int threads,
                            const std::atomic<bool>* stop = nullptr) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

struct StageRun {
  std::string stage;
  int start = 0;
  std::string algorithm;
  unsigned long seed = 0;
  std::string status;  // NLopt's outcome
  int evaluations = 0;
};

struct TuningResult {
  std::string status = "complete";        // or "interrupted"
  std::vector<TuningEvaluation> history;  // [0] is the baseline
  std::vector<StageRun> runs;
  std::optional<std::size_t> best;  // the best feasible evaluation
  std::size_t least_violating = 0;  // the evaluation of least max g (ties: lower J, earlier)
  int threads = 1;
  double seconds = 0.0;
};

struct TuningOptions {
  int threads = 0;  // overrides the study's when > 0
  const std::atomic<bool>* stop = nullptr;
  bool progress = false;  // a line per stage on stderr
};

TuningResult run_tuning_study(const TuningStudyConfig& study, const TuningOptions& options = {});

// The ranking used for the best point and for the starts of local stages: failed ones last,
// feasible first, then by settling time (sample grid), J and index; infeasible ones by
// violation, J and index.
bool better_evaluation(const TuningEvaluation& a, std::size_t ia, const TuningEvaluation& b,
                       std::size_t ib);

// The order of TuningResult::least_violating: failed ones last, then by violation and J.
bool less_violating(const TuningEvaluation& a, const TuningEvaluation& b);

// An experiment file with two controllers, "tuned" (the weights of `tuned`) and "baseline", on
// the study's scenario for initial state 0 and its plant, every number with 17 significant
// digits: `sdre run` on it repeats the study's runs bit for bit.
std::string best_experiment_yaml(const TuningStudyConfig& study, const ControllerConfig& tuned);

nlohmann::json evaluation_json(const TuningEvaluation& e);
// DIR/tuning.json's content; `verification` is added under that key when not null.
nlohmann::json tuning_json(const TuningStudyConfig& study, const TuningResult& result,
                           const nlohmann::json& verification);

}  // namespace sdre
