#pragma once
// A description of the machine for provenance: CPU model and core count (no host names or paths).
#include <string>

namespace vem::protocol {
std::string machine_description();
}
