// tabor — the one command-line program of the Tabor suite (its commands: program.cpp).
#include "program.hpp"

int main(int argc, char** argv) { return tabor::cli::tabor_main(argc, argv); }
