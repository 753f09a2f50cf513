// The process's peak resident memory so far (the kernel's high-water mark of its resident set).
#pragma once

namespace strata {

// In megabytes (10^6 bytes); 0 where the system does not report it.
double peakResidentMegabytes();

}  // namespace strata
