// Where something was said in the deck: used in error messages after parsing.
#pragma once

#include <string>

namespace neckdyn {

struct SourceLoc {
  std::string file;
  int line = 0;
};

}  // namespace neckdyn
