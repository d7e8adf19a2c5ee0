#pragma once
//! The report of the main job on a robot given as a file (issue 13 item 7): figures for N
//! joints drawn from the files the pipeline writes (plan.csv, clik.csv, log_<case>.csv,
//! history.csv) and from its summary, with captions computed from this run's numbers (which
//! joint errs most, how close a joint comes to its limits or its effort limit, which base
//! parameters are poorly excited, where the tuning found its best cost), and an index.html
//! with the summary's tables. `robotune report --problem FILE` is a thin consumer of it.

#include <functional>
#include <string>
#include <vector>

#include "robotune/pipeline/chain_pipeline.hpp"
#include "robotune/problem/problem.hpp"
#include "robotune/report/figure.hpp"

namespace robotune {

//! The figures of a chain run whose files are in `dir` (the pipeline's file names), written
//! into `dir` (PNG and SVG, data in `dir`/data). A stage that did not run adds no figure.
std::vector<Figure> plot_chain_run(const Problem& problem, const ChainPipelineSummary& summary,
                                   const std::string& dir);

struct ChainReportResult {
  ChainPipelineSummary summary;
  std::vector<Figure> figures;
  std::string index;  //!< path of index.html
};

//! Runs the whole main job on `problem` (robot.file set) with its files in `dir`, draws its
//! figures and writes `dir`/index.html. `progress` (optional) is told each step.
ChainReportResult write_chain_report(const Problem& problem, const std::string& dir,
                                     const std::function<void(const std::string&)>& progress = {});

}  // namespace robotune
