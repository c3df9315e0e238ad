// surfcast bench --singular (app/bench_singular.cpp).
#pragma once

#include <string>
#include <vector>

namespace sc::app {

const std::vector<std::string>& singularBenchRecords(); // what "records" names
int runSingularBench(std::vector<std::string> names, int repeat);

} // namespace sc::app
