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

class Error;
// What the command line prints for an error of the run with case `file`: an error of a solver or
// the model that names a bare key of the case ("solver.dt") gets the file in front.
std::string error_message(const Error& e, const std::string& file);

// `pdshell run`: 0 on success; throws pdshell::Error on bad input or a failed solve.
int run_case(const std::string& file, const std::string& outdir,
             const std::vector<std::string>& sets, const std::string& restart);
// `pdshell check`: validates the case and prints the model size and estimates (rank 0 only).
int check_case(const std::string& file, const std::vector<std::string>& sets);

}  // namespace pdshell
