#include "pkmdyn/generator/backend.hpp"
#include "pkmdyn/generator/backends/c.hpp"
#include "pkmdyn/generator/backends/cpp.hpp"

namespace pkmdyn::gen {

const std::vector<const backend*>& backends() {
  static const std::vector<const backend*> all = {&cpp_backend(), &c_backend()};
  return all;
}

}  // namespace pkmdyn::gen
