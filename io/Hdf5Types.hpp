#pragma once
/// \file
/// \brief The HDF5 native type of each C++ element type the io files write (host only).

#include <hdf5.h>

#include <cstdint>

namespace oredem::io_detail {

/// \brief HDF5 native type of T (double, int, std::int64_t, std::uint8_t).
template <class T>
hid_t h5_type();
template <>
inline hid_t h5_type<double>() { return H5T_NATIVE_DOUBLE; }
template <>
inline hid_t h5_type<int>() { return H5T_NATIVE_INT; }
template <>
inline hid_t h5_type<std::int64_t>() { return H5T_NATIVE_INT64; }
template <>
inline hid_t h5_type<std::uint8_t>() { return H5T_NATIVE_UINT8; }

}  // namespace oredem::io_detail
