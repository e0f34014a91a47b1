#include "twtlkit/mdp/distance.hpp"

namespace twtlkit::mdp {

std::vector<std::uint32_t> distance_to_accepting(const ProductMdp& product) {
  const std::uint32_t n = product.num_states();
  // Reversed intended edges in CSR form: for each p', the states p with an intended p -> p'.
  std::vector<std::uint32_t> begin(std::size_t{n} + 1, 0);
  // Absorbing states are skipped: their distance never depends on their (self-loop) successors.
  const auto for_each_edge = [&](auto&& f) {
    for (std::uint32_t p = 0; p < n; ++p) {
      const ProductState from(p);
      if (product.absorbing(from)) continue;
      for (ProductChoice c = product.first_choice(from); c < product.end_choice(from); c = ProductChoice(c.value() + 1))
        for (ProductState t : product.intended(c)) f(p, t.value());
    }
  };
  for_each_edge([&](std::uint32_t, std::uint32_t t) { ++begin[t + 1]; });
  for (std::uint32_t i = 0; i < n; ++i) begin[i + 1] += begin[i];
  std::vector<std::uint32_t> pred(begin[n]);
  std::vector<std::uint32_t> fill(begin.begin(), begin.end() - 1);
  for_each_edge([&](std::uint32_t from, std::uint32_t t) { pred[fill[t]++] = from; });
  std::vector<std::uint32_t> dist(n, kInfiniteDistance);
  std::vector<std::uint32_t> queue;
  queue.reserve(n);
  for (std::uint32_t p = 0; p < n; ++p)
    if (product.accepting(ProductState(p))) {
      dist[p] = 0;
      queue.push_back(p);
    }
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::uint32_t t = queue[head];
    for (std::uint32_t k = begin[t]; k < begin[t + 1]; ++k) {
      const std::uint32_t from = pred[k];
      if (dist[from] == kInfiniteDistance) {
        dist[from] = dist[t] + 1;
        queue.push_back(from);
      }
    }
  }
  return dist;
}

}  // namespace twtlkit::mdp
