/// \file
/// The basereact command line as a library call: a program that registers its own planners
/// (planners/planners.h: RegisterPlanner) and then calls Main is a full basereact front end, its
/// bench children (`/proc/self/exe run ...`) included. docs/own-planner.md.
#ifndef BASEREACT_APP_MAIN_H_
#define BASEREACT_APP_MAIN_H_

#include "sys/build_info.h"  // an installed package's default data directory (DataDirectory)

namespace basereact {

/// The whole `basereact` command line (run, bench, list, render, plot, compare, reproduce,
/// fastest; `--help` lists them), as main() runs it.
/// \param[in] argc  number of arguments, the program name included (dim >= 1)
/// \param[in] argv  the arguments (dim argc); argv[0] is the program name
/// \return the exit status: 0 success; 2 bad input (unknown scenario, planner or key, malformed
///         MJCF or scenario); 1 a run that started and failed; 128 + signal when interrupted
int Main(int argc, char** argv);

}  // namespace basereact

#endif  // BASEREACT_APP_MAIN_H_
