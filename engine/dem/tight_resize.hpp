#pragma once
// Resizing without std::vector's doubling: a list that outgrows its capacity by one entry would
// otherwise hold up to twice the memory it needs, build after build.
#include <cstddef>
#include <vector>

namespace vem::dem {

// v.size() == n; when v must grow, its capacity becomes n plus an eighth (reserve allocates
// exactly what it is asked for).
template <class T>
void resize_tight(std::vector<T>& v, std::size_t n) {
  if (n > v.capacity()) v.reserve(n + n / 8);
  v.resize(n);
}

// Makes v hold at least `need` elements for a writer that does not know its final count: grows
// by a quarter, and exposes the whole capacity as size (the writer trims it when done).
template <class T>
void grow_for(std::vector<T>& v, std::size_t need) {
  if (need <= v.size()) return;
  if (need > v.capacity()) v.reserve(need + need / 4 + 1024);
  v.resize(v.capacity());
}

}  // namespace vem::dem
