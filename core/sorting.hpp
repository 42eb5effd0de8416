#pragma once
// Small sorts of the steppers' per-step lists, each giving exactly the
// sequence std::sort would for a strict order (results depend on these
// orders bit for bit).

#include <algorithm>
#include <cstring>
#include <cstdint>
#include <utility>
#include <vector>

namespace pb {

// Insertion sort of a nearly sorted [first, last) by less: false (the range
// a permutation of what it was) once it has moved entries more than
// max_moves places in all.
template <class T, class Less>
inline bool insertion_sort_within(T* first, T* last, Less less, std::size_t max_moves = SIZE_MAX) {
    std::size_t moves = 0;
    for (T* a = first + (first != last); a < last; ++a) {
        const T entry = *a;
        T* b = a;
        for (; b > first && less(entry, b[-1]); --b) {
            *b = b[-1];
            if (++moves > max_moves) {
                b[-1] = entry;  // (it stands where the entry it passed stood)
                return false;
            }
        }
        *b = entry;
    }
    return true;
}

// (key, index) entries, ordered by key then index: the support pass orders
// every contact of a bed by height at every step.
using KeyedIndex = std::pair<double, std::int32_t>;

// Sorts v, whose entries are in ascending index order, by (key, index): a
// least-significant-digit radix sort of the keys' bits, each pass a stable
// scatter, so equal keys keep their index order. Its cost does not depend on
// how the keys cluster (a bed's heights come in layers), but its six
// 2048-entry counts cost as much as std::sort of a few hundred entries, so
// shorter lists go to std::sort. A digit that all keys share is skipped.
// Keys must not be NaN; -0 sorts as +0, as the pair comparison has it.
inline void sort_by_key(std::vector<KeyedIndex>& v, std::vector<KeyedIndex>& scratch,
                        std::vector<std::uint32_t>& counts) {
    constexpr int kBits = 11, kDigits = 6;  // 66 bits cover the key's 64
    constexpr std::size_t kRadix = std::size_t(1) << kBits;
    const std::size_t n = v.size();
    constexpr std::size_t kRadixMinEntries = 256;
    if (n < kRadixMinEntries) return std::sort(v.begin(), v.end());
    // the key's bits as an unsigned number in the key's order: negative keys
    // reversed, positive ones above them
    auto bits_of = [](double key) {
        key += 0.0;  // -0 -> +0
        std::uint64_t b;
        std::memcpy(&b, &key, sizeof b);
        return (b >> 63) ? ~b : b | (std::uint64_t(1) << 63);
    };
    counts.assign(kDigits * kRadix, 0);
    for (const auto& e : v) {
        const std::uint64_t b = bits_of(e.first);
        for (int d = 0; d < kDigits; ++d) ++counts[d * kRadix + ((b >> (d * kBits)) & (kRadix - 1))];
    }
    scratch.resize(n);
    for (int d = 0; d < kDigits; ++d) {
        std::uint32_t* start = counts.data() + d * kRadix;
        if (std::find(start, start + kRadix, std::uint32_t(n)) != start + kRadix) continue;  // shared by all
        std::uint32_t sum = 0;
        for (std::size_t b = 0; b < kRadix; ++b) sum += std::exchange(start[b], sum);
        for (const auto& e : v) scratch[start[(bits_of(e.first) >> (d * kBits)) & (kRadix - 1)]++] = e;
        v.swap(scratch);
    }
}

}  // namespace pb
