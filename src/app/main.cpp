// surfcast: parses the command line and hands over to the command library (app/cli.cpp).
#include "app/commands.h"

int main(int argc, char** argv) { return sc::app::runCli(argc, argv); }
