// SPDX-License-Identifier: MIT
// `jointbench history report`: one static HTML page of a History (history_series.h), with no
// script, no stylesheet or font from elsewhere and no network: everything is inline.
//
// The page: the stored runs (revision, dirty flag, version, date, suite, rows, machine); the
// regressions, listed; then per case one inline SVG chart of the cheapest time to each accuracy
// level against the runs in the order they were added (x: one column per run, labelled with
// its short revision and date; y: wall seconds, logarithmic), each point with a bar for the
// spread of its repetitions and a tooltip (<title>) naming the run, the method, N, the
// tolerance, the error and the times; a point flagged slower is ringed in red, a level lost is
// a red cross at the top of its column; below the chart, the accuracy regressions of its rows.
// The DOM, for tests and scripts: each chart is <svg class="history-chart" data-case=CASE>,
// each level a <g class="series" data-level="1e-04" data-points=K> (K: points drawn), each
// point a <circle class="point[ slower| faster]" data-revision=REV data-seconds=T>, each lost
// level a <text class="lost">, each accuracy regression of a case's rows an <li
// class="row-regression"> under its chart (and an <li class="accuracy"> in the list at the top);
// the page's <body> has data-runs, data-cases and data-regressions.
#pragma once

#include <string>

#include "bench/history/history_series.h"

namespace jb {

// The page; `db_path` is named in its header.
std::string HistoryHtml(const History& history, const std::string& db_path);

}  // namespace jb
