#pragma once
/** @file
 * A small thread-safe cache of the most recently used values, for derived data that is costly
 * to build and keyed by what it is built from (e.g. collision geometry by its bytes).
 */
#include <algorithm>
#include <cstddef>
#include <memory>
#include <mutex>
#include <utility>
#include <vector>

namespace clearstep::detail {

/** Keeps the N most recently used (key, value) pairs; keys are compared with ==. */
template <class Key, class Value, std::size_t N = 4>
class RecentCache {
 public:
  /** The value for `key`, from the cache or from build() (called outside the lock: two threads
   *  may both build the same value, and one result is kept). */
  template <class Build>
  std::shared_ptr<const Value> get(Key key, Build&& build) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < entries_.size(); ++i)
        if (entries_[i].first == key) {
          auto hit = entries_[i].second;
          std::rotate(entries_.begin(), entries_.begin() + static_cast<std::ptrdiff_t>(i),
                      entries_.begin() + static_cast<std::ptrdiff_t>(i) + 1);  // most recent first
          return hit;
        }
    }
    auto built = std::make_shared<const Value>(build());
    std::lock_guard<std::mutex> lock(mutex_);
    entries_.insert(entries_.begin(), {std::move(key), built});
    if (entries_.size() > N) entries_.pop_back();
    return built;
  }

 private:
  std::mutex mutex_;
  std::vector<std::pair<Key, std::shared_ptr<const Value>>> entries_;
};

}  // namespace clearstep::detail
