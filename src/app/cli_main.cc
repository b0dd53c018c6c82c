// The `basereact` executable: the command line of app/main.h, nothing registered on top.
#include "app/main.h"

int main(int argc, char** argv) { return basereact::Main(argc, argv); }
