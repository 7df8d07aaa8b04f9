// The HDF5 layer of the checkpoint file (io/checkpoint.cpp): a checksum over
// what is written, handles, and the Writer and Reader that CheckpointAccess::visit
// walks alike. Internal to io/checkpoint.cpp.
#pragma once
#include <hdf5.h>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cstring>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/vec.hpp"

namespace demcrete::checkpoint_hdf5 {

// FNV-1a, 64 bits, over every dataset's and attribute's name, size and bytes, in visiting order.
struct Fnv1a {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  void add(const void* data, std::size_t bytes) {
    const auto* b = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < bytes; ++i) hash = (hash ^ b[i]) * 0x100000001b3ull;
  }
  void add_item(const std::string& path, const void* data, std::size_t bytes) {
    add(path.data(), path.size());
    const std::uint64_t n = bytes;
    add(&n, sizeof n);
    add(data, bytes);
  }
};

// The stored element of a value type: its HDF5 type and the number of columns.
template <class T>
struct Element {
  using Scalar = T;
  static constexpr std::size_t columns = 1;
};
template <>
struct Element<Vec3> {
  using Scalar = double;
  static constexpr std::size_t columns = 3;
};
template <>
struct Element<std::array<double, 4>> {
  using Scalar = double;
  static constexpr std::size_t columns = 4;
};

template <class S>
hid_t native_type() {
  if constexpr (std::is_same_v<S, double>) return H5T_NATIVE_DOUBLE;
  else if constexpr (std::is_same_v<S, std::uint8_t>) return H5T_NATIVE_UINT8;
  else if constexpr (std::is_same_v<S, std::uint32_t>) return H5T_NATIVE_UINT32;
  else if constexpr (std::is_same_v<S, std::int32_t>) return H5T_NATIVE_INT32;
  else if constexpr (std::is_same_v<S, std::int64_t>) return H5T_NATIVE_INT64;
  else if constexpr (std::is_same_v<S, std::uint64_t>) return H5T_NATIVE_UINT64;
  else static_assert(sizeof(S) == 0, "no HDF5 type for this element");
}

// An HDF5 handle closed by its destructor.
class Handle {
 public:
  Handle(hid_t id, herr_t (*close)(hid_t)) : id_(id), close_(close) {}
  Handle(const Handle&) = delete;
  Handle& operator=(const Handle&) = delete;
  Handle(Handle&& other) noexcept : id_(other.id_), close_(other.close_) { other.id_ = -1; }
  ~Handle() {
    if (id_ >= 0) close_(id_);
  }
  hid_t get() const { return id_; }
  bool valid() const { return id_ >= 0; }

 private:
  hid_t id_;
  herr_t (*close_)(hid_t);
};

inline Handle string_type(std::size_t length) {
  Handle t(H5Tcopy(H5T_C_S1), H5Tclose);
  H5Tset_size(t.get(), std::max<std::size_t>(1, length));
  H5Tset_strpad(t.get(), H5T_STR_NULLPAD);
  return t;
}

inline std::pair<std::string, std::string> split_path(const std::string& path) {
  const std::size_t slash = path.rfind('/');
  std::string group(1, '/');  // appended, not "/" + ...: GCC 12's -Wrestrict misfires on that
  if (slash == std::string::npos) return {group, path};
  group.append(path, 0, slash);
  return {group, path.substr(slash + 1)};
}

inline void silence_hdf5() {
  static const bool done = [] { return H5Eset_auto2(H5E_DEFAULT, nullptr, nullptr) >= 0; }();
  (void)done;
}

class Writer {
 public:
  static constexpr bool writing = true;

  explicit Writer(const std::string& path) : path_(path), file_(create(path), H5Fclose) {
    if (!file_.valid()) fail("cannot create the file");
  }
  void close() {
    if (H5Fflush(file_.get(), H5F_SCOPE_GLOBAL) < 0) fail("cannot write the file");
  }

  template <class T>
  void values(const std::string& name, const std::vector<T>& v) {
    values(name, v.data(), v.size());
  }
  // The rows [data, data + rows) as one dataset.
  template <class T>
  void values(const std::string& name, const T* data, std::size_t rows) {
    using S = typename Element<T>::Scalar;
    constexpr std::size_t cols = Element<T>::columns;
    const hsize_t dims[2] = {static_cast<hsize_t>(rows), cols};
    Handle space(H5Screate_simple(cols == 1 ? 1 : 2, dims, nullptr), H5Sclose);
    Handle set(H5Dcreate2(file_.get(), ("/" + name).c_str(), native_type<S>(), space.get(), link_properties(),
                          H5P_DEFAULT, H5P_DEFAULT),
               H5Dclose);
    static const S none{};
    const void* bytes = rows == 0 ? static_cast<const void*>(&none) : static_cast<const void*>(data);
    if (!set.valid() || H5Dwrite(set.get(), native_type<S>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, bytes) < 0)
      fail("cannot write " + name);
    checksum.add_item(name, data, rows * sizeof(T));
  }

  template <class T>
  void scalar(const std::string& name, const T& x) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    write_attribute(name, native_type<T>(), space.get(), &x);
    checksum.add_item(name, &x, sizeof x);
  }

  void text(const std::string& name, const std::string& s) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle type = string_type(s.size());
    const std::string padded = s.empty() ? std::string(1, '\0') : s;
    Handle set(H5Dcreate2(file_.get(), ("/" + name).c_str(), type.get(), space.get(), link_properties(), H5P_DEFAULT,
                          H5P_DEFAULT),
               H5Dclose);
    if (!set.valid() || H5Dwrite(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, padded.data()) < 0)
      fail("cannot write " + name);
    checksum.add_item(name, s.data(), s.size());
  }

  // Root attributes outside the checksum (the format, the version, the checksum itself).
  void header_text(const std::string& name, const std::string& s) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    Handle type = string_type(s.size());
    const std::string padded = s.empty() ? std::string(1, '\0') : s;
    write_attribute(name, type.get(), space.get(), padded.data());
  }
  template <class T>
  void header_scalar(const std::string& name, const T& x) {
    Handle space(H5Screate(H5S_SCALAR), H5Sclose);
    write_attribute(name, native_type<T>(), space.get(), &x);
  }

  Fnv1a checksum;

 private:
  static hid_t create(const std::string& path) {
    Handle access(H5Pcreate(H5P_FILE_ACCESS), H5Pclose);
    // Object headers with checksums of their own (the 1.8 format and later).
    H5Pset_libver_bounds(access.get(), H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    return H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, access.get());
  }
  hid_t link_properties() {
    if (!lcpl_) {
      lcpl_ = std::make_unique<Handle>(H5Pcreate(H5P_LINK_CREATE), H5Pclose);
      H5Pset_create_intermediate_group(lcpl_->get(), 1);
    }
    return lcpl_->get();
  }
  hid_t group(const std::string& g) {
    if (g == "/") return H5Oopen(file_.get(), "/", H5P_DEFAULT);
    if (H5Lexists(file_.get(), g.c_str(), H5P_DEFAULT) > 0) return H5Oopen(file_.get(), g.c_str(), H5P_DEFAULT);
    return H5Gcreate2(file_.get(), g.c_str(), link_properties(), H5P_DEFAULT, H5P_DEFAULT);
  }
  void write_attribute(const std::string& name, hid_t type, hid_t space, const void* data) {
    const auto [g, leaf] = split_path(name);
    Handle object(group(g), H5Oclose);
    Handle attribute(H5Acreate2(object.get(), leaf.c_str(), type, space, H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid() || H5Awrite(attribute.get(), type, data) < 0) fail("cannot write " + name);
  }
  [[noreturn]] void fail(const std::string& what) const { throw std::runtime_error(path_ + ": " + what); }

  std::string path_;
  Handle file_;
  std::unique_ptr<Handle> lcpl_;
};

class Reader {
 public:
  static constexpr bool writing = false;

  explicit Reader(const std::string& path) : path_(path), file_(open(path), H5Fclose) {
    if (!file_.valid()) fail("not a readable HDF5 file (truncated or damaged?)");
  }

  template <class T>
  void values(const std::string& name, std::vector<T>& v) {
    v.clear();
    append(name, v);
  }
  // The dataset's rows after those v holds already.
  template <class T>
  void append(const std::string& name, std::vector<T>& v) {
    using S = typename Element<T>::Scalar;
    constexpr std::size_t cols = Element<T>::columns;
    Handle set(H5Dopen2(file_.get(), ("/" + name).c_str(), H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail("damaged: no dataset " + name);
    Handle space(H5Dget_space(set.get()), H5Sclose);
    hsize_t dims[2] = {0, 0};
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (rank != (cols == 1 ? 1 : 2) || H5Sget_simple_extent_dims(space.get(), dims, nullptr) < 0 ||
        (cols > 1 && dims[1] != cols))
      fail("damaged: dataset " + name + " has the wrong shape");
    check_rows(name, dims[0]);
    const std::size_t base = v.size();
    v.resize(base + dims[0]);
    static S none{};
    void* data = dims[0] == 0 ? static_cast<void*>(&none) : static_cast<void*>(v.data() + base);
    if (H5Dread(set.get(), native_type<S>(), H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0)
      fail("damaged: cannot read dataset " + name);
    checksum.add_item(name, v.data() + base, dims[0] * sizeof(T));
  }

  template <class T>
  void scalar(const std::string& name, T& x) {
    read_attribute(name, native_type<T>(), &x);
    checksum.add_item(name, &x, sizeof x);
  }

  void text(const std::string& name, std::string& s) {
    Handle set(H5Dopen2(file_.get(), ("/" + name).c_str(), H5P_DEFAULT), H5Dclose);
    if (!set.valid()) fail("damaged: no dataset " + name);
    Handle stored(H5Dget_type(set.get()), H5Tclose);
    const std::size_t size = H5Tget_size(stored.get());
    if (H5Tget_class(stored.get()) != H5T_STRING || size == 0) fail("damaged: dataset " + name + " is not text");
    Handle type = string_type(size);
    s.assign(size, '\0');
    if (H5Dread(set.get(), type.get(), H5S_ALL, H5S_ALL, H5P_DEFAULT, s.data()) < 0)
      fail("damaged: cannot read dataset " + name);
    while (!s.empty() && s.back() == '\0') s.pop_back();
    checksum.add_item(name, s.data(), s.size());
  }

  std::string header_text(const std::string& name) {
    Handle attribute(H5Aopen_by_name(file_.get(), "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid()) return {};
    Handle stored(H5Aget_type(attribute.get()), H5Tclose);
    const std::size_t size = H5Tget_size(stored.get());
    if (H5Tget_class(stored.get()) != H5T_STRING || size == 0) return {};
    Handle type = string_type(size);
    std::string s(size, '\0');
    if (H5Aread(attribute.get(), type.get(), s.data()) < 0) return {};
    while (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }
  template <class T>
  bool header_scalar(const std::string& name, T& x) {
    Handle attribute(H5Aopen_by_name(file_.get(), "/", name.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    return attribute.valid() && H5Aread(attribute.get(), native_type<T>(), &x) >= 0;
  }

  [[noreturn]] void fail(const std::string& what) const { throw CheckpointError(path_, what); }

  Fnv1a checksum;

 private:
  static hid_t open(const std::string& path) {
    silence_hdf5();
    if (H5Fis_hdf5(path.c_str()) <= 0) return -1;
    return H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  }
  // Every dataset of one group has one row per item of that group (the
  // scenario's named values excepted: each has a length of its own).
  void check_rows(const std::string& name, hsize_t rows) {
    const std::string g = split_path(name).first;
    if (g == "/scenario_state/values") return;
    auto [it, inserted] = rows_.emplace(g, rows);
    if (!inserted && it->second != rows)
      fail("damaged: dataset " + name + " has " + std::to_string(rows) + " rows, the others of " + g + " " +
           std::to_string(it->second));
  }
  void read_attribute(const std::string& name, hid_t type, void* data) {
    const auto [g, leaf] = split_path(name);
    Handle attribute(H5Aopen_by_name(file_.get(), g.c_str(), leaf.c_str(), H5P_DEFAULT, H5P_DEFAULT), H5Aclose);
    if (!attribute.valid() || H5Aread(attribute.get(), type, data) < 0) fail("damaged: cannot read attribute " + name);
  }

  std::string path_;
  Handle file_;
  std::map<std::string, hsize_t> rows_;
};

}  // namespace demcrete::checkpoint_hdf5
