#include "time/Colouring.hpp"

#include <algorithm>

namespace aeromol::time {

std::vector<int> greedyColouring(const std::vector<std::vector<std::size_t>>& item_resources, std::size_t resources,
                                 std::size_t& colours) {
  std::vector<std::vector<std::size_t>> users(resources);
  for (std::size_t it = 0; it < item_resources.size(); ++it)
    for (std::size_t r : item_resources[it]) users[r].push_back(it);
  std::vector<int> colour(item_resources.size(), -1);
  std::vector<std::size_t> taken;
  colours = 0;
  for (std::size_t it = 0; it < item_resources.size(); ++it) {
    taken.clear();
    for (std::size_t r : item_resources[it])
      for (std::size_t other : users[r])
        if (colour[other] >= 0) taken.push_back(static_cast<std::size_t>(colour[other]));
    std::sort(taken.begin(), taken.end());
    std::size_t k = 0;  // the smallest colour not taken
    for (std::size_t t : taken) {
      if (t == k)
        ++k;
      else if (t > k)
        break;
    }
    colour[it] = static_cast<int>(k);
    colours = std::max(colours, k + 1);
  }
  return colour;
}

}  // namespace aeromol::time
