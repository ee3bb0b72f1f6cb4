// The memory budget of one input (docs/VERDICTS.md "Verdicts fail closed": image headers are read
// and the decoded size held to a memory budget before decoding). A 100-byte PNG can claim
// 65535 x 65535 pixels; without the budget plumb would try to allocate 64 GiB and die of
// std::bad_alloc (or the OOM killer) instead of naming the file.
//
// The budget holds per input (one image, one cube map, one procedural mesh), not summed over
// a scene: it is there to refuse what cannot be meant, not to account for every byte.
#pragma once

#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>

namespace plumb {

// The budget in bytes: what setMemoryBudget set (the global `--memory-limit SIZE`), else
// half of the physical memory (sysconf(_SC_PHYS_PAGES) x _SC_PAGESIZE).
uint64_t memoryBudget();
// 0 restores the default.
void setMemoryBudget(uint64_t bytes);

// "512M", "8G", "1.5G", "64K", "1T", "1048576" (bytes); K, M, G, T are binary (2^10, 2^20,
// ...), an optional "B" or "iB" may follow ("8GiB", "512MB"). nullopt when the text is not
// such a size, is zero, or does not fit 64 bits.
std::optional<uint64_t> parseByteSize(const std::string &text);

// "64.0 GiB", "512 MiB", "900 bytes".
std::string formatBytes(uint64_t bytes);

// "" when `bytes` fits the budget; else the end of an error message: "needs 64.0 GiB, over
// the memory budget of 11.5 GiB (half the physical memory; --memory-limit SIZE changes
// it)".
std::string overMemoryBudget(uint64_t bytes);

// Throws InputError(file, what + " " + overMemoryBudget(bytes)) when `bytes` is over the
// budget. `what` says what would be allocated ("image 65535x65535 x 4 channels, decoded
// as float,").
void checkMemoryBudget(const std::string &file, const std::string &what, uint64_t bytes);

// a x b x c ... in 64 bits, saturating at UINT64_MAX instead of wrapping, so that a product
// of header fields can be compared with the budget whatever the fields hold.
uint64_t saturatingProduct(std::initializer_list<uint64_t> factors);

}  // namespace plumb
