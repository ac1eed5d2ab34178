#pragma once
// The files of `sdre tune STUDY --out DIR`:
//   DIR/tuning.json  the study (see tuning_json), written before and again after the verification
//   DIR/best.yaml    the tuned and the baseline weights as an experiment (best_experiment_yaml)
//   DIR/best/        `sdre run DIR/best.yaml`'s outputs: the final verification run
//   DIR/tuning.html  convergence, trade-off and responses (analysis/plots/tuning_report.py)
// The verification loads best.yaml with the ordinary experiment loader and runs it exactly as
// `sdre run` does, then checks that its settling time and ITAE equal the study's, bit for bit.
#include <nlohmann/json.hpp>
#include <string>

#include "analysis/report.hpp"
#include "experiments/tuning_study.hpp"

namespace sdre {

// clang-tidy 14 blames the implicit members for nlohmann::json's, which are noexcept.
struct TuningOutputs {         // NOLINT(bugprone-exception-escape)
  nlohmann::json tuning;       // what DIR/tuning.json holds
  ReportResult run_report;     // DIR/best/report.html
  ReportResult tuning_report;  // DIR/tuning.html
};

// Writes every file above; `reports = false` writes the data only. Throws std::runtime_error
// naming a file it cannot write.
TuningOutputs write_tuning_outputs(const std::string& dir, const TuningStudyConfig& study,
                                   const TuningResult& result, bool reports = true);

}  // namespace sdre
