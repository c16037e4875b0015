#pragma once
// The training run's log: one line per iteration on stdout, and the same figures as CSV. On
// resume the CSV is cut back to the checkpoint, so it reads as if the run had never stopped.
#include <cstdint>
#include <filesystem>
#include <string>

#include "training/learner.hpp"

namespace eco::trainer_service {

class TrainingLog {
 public:
  // Opens (or creates) the CSV, keeping only the rows of iterations below `keep_below`.
  TrainingLog(std::filesystem::path csv_file, std::uint32_t keep_below, int total_iterations);
  // `elapsed_s` over `iterations_run` iterations of this process: the pace for the ETA.
  void record(const training::IterationReport& report, double elapsed_s, int iterations_run);

 private:
  std::filesystem::path csv_file_;
  int total_;
};

}  // namespace eco::trainer_service
