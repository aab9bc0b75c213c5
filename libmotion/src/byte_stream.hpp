#pragma once
// Values as bytes between the ranks of one job (process_group): the same program on the same
// kind of machine, so plain memory images; a reader checks that what it reads is there.

#include <cstdint>
#include <cstring>
#include <span>
#include <stdexcept>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace motion {

class byte_writer {
  public:
    template <class T>
    void value(const T& v) {
        static_assert(std::is_trivially_copyable_v<T>);
        bytes_.append(reinterpret_cast<const char*>(&v), sizeof v);
    }
    template <class T>
    void values(std::span<const T> list) {
        static_assert(std::is_trivially_copyable_v<T>);
        value(static_cast<std::uint64_t>(list.size()));
        if (!list.empty()) bytes_.append(reinterpret_cast<const char*>(list.data()), list.size_bytes());
    }
    void text(std::string_view s) { values(std::span(s.data(), s.size())); }
    std::string bytes() && { return std::move(bytes_); }

  private:
    std::string bytes_;
};

class byte_reader {
  public:
    explicit byte_reader(std::string_view bytes) : rest_(bytes), size_(bytes.size()) {}
    explicit byte_reader(std::string&&) = delete;  // would read a temporary gone
    template <class T>
    T value() {
        T v;
        std::memcpy(&v, take(sizeof v).data(), sizeof v);
        return v;
    }
    template <class T>
    std::vector<T> values() {
        const auto count = value<std::uint64_t>();
        if (count > rest_.size() / sizeof(T)) throw std::runtime_error("a rank's message is cut short");
        std::vector<T> list(count);
        if (count > 0) std::memcpy(list.data(), take(count * sizeof(T)).data(), count * sizeof(T));
        return list;
    }
    std::string text() {
        const auto chars = values<char>();
        return {chars.begin(), chars.end()};
    }
    bool done() const { return rest_.empty(); }
    /// Bytes read so far.
    std::size_t consumed() const { return size_ - rest_.size(); }

  private:
    std::string_view take(std::size_t n) {
        if (n > rest_.size()) throw std::runtime_error("a rank's message is cut short");
        const auto part = rest_.substr(0, n);
        rest_.remove_prefix(n);
        return part;
    }
    std::string_view rest_;
    std::size_t size_;
};

}  // namespace motion
