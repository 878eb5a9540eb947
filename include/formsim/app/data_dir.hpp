#pragma once
/// @file
/// Where formsim finds its data (models/, scripts/, scenarios/, studies/) at run time.

#include <string>

namespace formsim {

/// $FORMSIM_DATA_DIR when set; else, for an installed formsim program or Python package, the
/// data installed with it (<prefix>/share/formsim, found relative to the program or the
/// extension module, so a moved prefix still works); else the source tree the build came from.
std::string DataDir();

}  // namespace formsim
