#pragma once
// Greedy colouring for sparse Jacobians by grouped perturbations: items (columns) that touch a
// common resource (a row) get different colours, so perturbing all items of one colour at once
// leaves every row depending on at most one of them.
#include <cstddef>
#include <vector>

namespace aeromol::time {

// item_resources[i]: the resources item i touches (each < resources). Returns the colour of each
// item and sets `colours` to their number.
std::vector<int> greedyColouring(const std::vector<std::vector<std::size_t>>& item_resources, std::size_t resources,
                                 std::size_t& colours);

}  // namespace aeromol::time
