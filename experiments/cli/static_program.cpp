// The static program of experiments/cli/program.hpp: maps its hot pages and puts its heap on a
// huge page before the static initialisers run, ends a command that succeeded without its
// destructors, and hands a command that needs a plugin over to the full program.
#include <link.h>
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <stdexcept>
#include <string>

#include "experiments/cli/program.hpp"
#include "solvers/plugin.hpp"

// Empty, and placed by the link order just after the code that typical runs execute: its
// address is where that code ends (map_hot_pages).
extern "C" __attribute__((noinline, used)) void sdre_hot_code_end() { asm volatile(""); }

namespace sdre {
namespace cli {
namespace {

#ifdef SDRE_LINK_ORDERED
constexpr bool kLinkOrdered = true;
#else
constexpr bool kLinkOrdered = false;
#endif

char** g_argv = nullptr;
void* g_heap_pad = nullptr;  // keep_heap_on_huge_pages()

// Puts the heap the run allocates from on a transparent huge page. On the machines of issue 4 a
// first touch of a 4 KiB page costs about 11 us, and unmapping it at exit as much again; a 1 s
// `sdre run` touches about 100 heap pages (the trajectory, the CSV buffer, the YAML trees), where
// one 2 MiB page costs 0.1-0.4 ms (benchmarks/README.md). It runs before the static initialisers,
// whose allocations (the locale, CLI11's validators, libgfortran's units) then land on the huge
// page too: 6 faults fewer (tenth session). It arranges where malloc's memory comes from, with
// mallopt() and one allocation:
//   - large blocks come from the heap, not from mmap, and the heap is never trimmed;
//   - the heap grows by enough that it reaches 4 MiB past the next 2 MiB boundary B;
//   - g_heap_pad, which fills the top of the heap up to just below B, is never freed: it is address
//     space, not memory (only its header is written); freed, it would merge back into the top
//     and the next allocations would again come from below B;
//   - [B, B + 4 MiB) is advised MADV_HUGEPAGE before anything there is touched.
// Where any step does not apply (no THP, a heap that is not contiguous), the run is as before.
void keep_heap_on_huge_pages() {
  constexpr std::uintptr_t kHugePage = std::uintptr_t{2} << 20;
  constexpr std::size_t kAdvised = 2 * kHugePage;
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 128 << 20);
  mallopt(M_TOP_PAD, static_cast<int>(kAdvised + kHugePage));
  char* const end = static_cast<char*>(sbrk(0));
  const auto end_address = reinterpret_cast<std::uintptr_t>(end);
  const std::size_t top_size = mallinfo2().keepcost;  // the top chunk, which ends at `end`
  if (end_address == static_cast<std::uintptr_t>(-1) || top_size > end_address) return;
  char* const boundary = end + (((end_address + kHugePage - 1) & ~(kHugePage - 1)) - end_address);
  char* const top = end - top_size;
  constexpr std::ptrdiff_t kHeaders = 64;  // this chunk's and the next top chunk's, below B
  if (boundary - top <= kHeaders) return;
  // NOLINTNEXTLINE(cppcoreguidelines-no-malloc): a chunk of malloc's own heap is the point
  g_heap_pad = std::malloc(static_cast<std::size_t>(boundary - top - kHeaders));
  if (g_heap_pad == nullptr || static_cast<char*>(sbrk(0)) < boundary + kAdvised) return;
  madvise(boundary, kAdvised, MADV_HUGEPAGE);
}

// Maps the hot code and the writable data before they are first touched, one system call for
// each: cheaper here than faulting them in page by page, 0.2-0.3 ms of a 6 ms `sdre run`
// (benchmarks/README.md, tenth session). The hot code is what the link order
// (cmake/sdre-link-order.txt) put at the front of the program's code, up to sdre_hot_code_end,
// which scripts/make-link-order lists last. Without the link order that function lies anywhere,
// and only the writable data is mapped. MADV_POPULATE_* is Linux 5.14's; on an older kernel the
// calls fail and nothing changes.
void advise(std::uintptr_t begin, std::uintptr_t end, int advice) {
  // NOLINTNEXTLINE(performance-no-int-to-ptr): the program headers give addresses as integers
  madvise(reinterpret_cast<void*>(begin), end - begin, advice);
}

int map_hot_pages(dl_phdr_info* info, std::size_t /*size*/, void* /*data*/) {
  constexpr int kPopulateRead = 22;   // MADV_POPULATE_READ and MADV_POPULATE_WRITE, which
  constexpr int kPopulateWrite = 23;  // glibc 2.36's headers do not name yet
  const auto page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const auto hot_end = reinterpret_cast<std::uintptr_t>(&sdre_hot_code_end);
  std::uintptr_t relro_begin = 0, relro_end = 0;  // made read-only before this runs
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    if (segment.p_type == PT_GNU_RELRO) {
      relro_begin = info->dlpi_addr + segment.p_vaddr;
      relro_end = relro_begin + segment.p_memsz;
    }
  }
  for (int i = 0; i < info->dlpi_phnum; ++i) {
    const ElfW(Phdr)& segment = info->dlpi_phdr[i];
    if (segment.p_type != PT_LOAD) continue;
    const std::uintptr_t begin = (info->dlpi_addr + segment.p_vaddr) & ~(page - 1);
    const std::uintptr_t end = info->dlpi_addr + segment.p_vaddr + segment.p_memsz;
    if ((segment.p_flags & PF_X) != 0 && kLinkOrdered && begin < hot_end && hot_end < end) {
      advise(begin, hot_end, kPopulateRead);
    } else if ((segment.p_flags & PF_W) != 0 && (end <= relro_begin || begin >= relro_end)) {
      advise(begin, end, kPopulateWrite);
    }
  }
  return 1;  // the program itself is the first object, and a static program has no other
}

void prepare_memory(int /*argc*/, char** /*argv*/, char** /*envp*/) {
  dl_iterate_phdr(&map_hot_pages, nullptr);
  keep_heap_on_huge_pages();
}

// Before the static initialisers: most of the faults before main are theirs.
__attribute__((section(".preinit_array"),
               used)) void (*const g_prepare_memory)(int, char**, char**) = &prepare_memory;

}  // namespace

void start_program(int /*argc*/, char** argv) { g_argv = argv; }

void end_program_after_success() {
  std::cout.flush();  // through to C's stdout (synchronised with stdio), which fflush writes
  std::fflush(nullptr);
  std::_Exit(0);
}

void need_plugins(const std::string& needed_for) {
  if (g_argv == nullptr) throw std::logic_error("need_plugins() before start_program()");
  const std::string identity = program_identity();
  std::string tried;
  for (const std::filesystem::path& folder : detail::program_plugin_folders()) {
    const std::filesystem::path full = folder / kFullProgramName;
    if (access(full.c_str(), X_OK) != 0) {
      tried += "\n  " + full.string() + " (" + std::strerror(errno) + ")";
      continue;
    }
    setenv(kHandoverVariable, identity.c_str(), 1);
    std::cout.flush();  // whatever execv would otherwise drop
    execv(full.c_str(), g_argv);
    tried += "\n  " + full.string() + " (cannot be run: " + std::strerror(errno) + ")";
    unsetenv(kHandoverVariable);
  }
  throw PluginError(std::string("this sdre is the static program, which does not open plugins; ") +
                    needed_for + " runs in the full program " + kFullProgramName +
                    ", which was not found; looked in:" + tried +
                    "\nBuild or install sdre whole (cmake --install puts " + kFullProgramName +
                    " beside the plugins, in LIBDIR/sdre).");
}

}  // namespace cli

namespace detail {

// This program's load_plugin(), in place of solvers/plugin.cpp's: with this object's definition
// on the link line, the linker never takes plugin.cpp out of libsdre_solvers.a, and sdre does not
// call dlopen (a static process cannot share its C library with a plugin's). Reaching it means a
// command did not call need_plugins() before needing a plugin: an error in words, not a crash.
const void* load_plugin(const char* file_name, const char* /*entry_point*/,
                        const char* needed_for) {
  throw PluginError(std::string("internal error: the static sdre cannot open the plugin ") +
                    file_name + ", needed for " + needed_for +
                    ", and the command did not hand over to " + cli::kFullProgramName +
                    " first (experiments/cli/program.hpp); run " + cli::kFullProgramName +
                    " (beside the plugins) with the same arguments, and please report it");
}

}  // namespace detail
}  // namespace sdre
