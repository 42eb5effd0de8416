// The atomic file writer and JSON builder moved to the studies library; this
// header stays for the window's code, which includes it by this path.
#pragma once

#include "studies/output_files.hpp"
