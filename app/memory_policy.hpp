#pragma once
// How the process allocates: set once, first thing in main().

namespace stipple::app {

/// Makes the C heap serve every thread and every size, keep what is freed for reuse, and back
/// its first `huge_bytes` with transparent huge pages where Linux allows them (the kernel's
/// "madvise" mode, Debian's default). A render allocates and frees large arrays stage after
/// stage; with 4 KiB pages each first touch is a page fault, which costs microseconds in a
/// virtual machine (about 7,500 of them for a 512 x 512 render before this). Only speed
/// changes: no output depends on where memory comes from. A no-op off glibc/Linux and under
/// AddressSanitizer.
void use_fast_heap(unsigned long huge_bytes);

}  // namespace stipple::app
