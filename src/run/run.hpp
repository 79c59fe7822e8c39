// A run from the command line's point of view: read and check a case, build the model, solve
// it with the case's solver and write the results (docs/input.md); or only check it. Shared by
// the serial and the distributed pdshell.
#pragma once
#include <string>
#include <vector>

namespace pdshell {

// The run log: "pdshell: ..." lines on stderr, from rank 0 only of a distributed run.
void set_log_rank(int rank);
void log_line(const std::string& s);
// True while the case is read and checked: an error then is the same on every process.
bool in_setup();

// `pdshell run`: 0 on success; throws pdshell::Error on bad input or a failed solve.
int run_case(const std::string& file, const std::string& outdir,
             const std::vector<std::string>& sets, const std::string& restart);
// `pdshell check`: validates the case and prints the model size and estimates (rank 0 only).
int check_case(const std::string& file, const std::vector<std::string>& sets);

}  // namespace pdshell
