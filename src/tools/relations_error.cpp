// relations_error: scores a TUM trajectory against the reference relations of a SLAM benchmark
// log (Kuemmerle et al. 2009); the logic and its exit codes live in core/slam2d/relations_error.
#include "entropy_explorer/core/slam2d/relations_error.h"

#include <iostream>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  return entropy_explorer::slam2d::RunRelationsError(args, std::cout, std::cerr);
}
