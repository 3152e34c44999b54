#pragma once
/// \file
/// \brief The motions a wall can have, in one list, and WallMotion: the record of one wall's
/// motion that the wall store keeps on the device.
///
/// Each motion is a small struct in core/motions/ (the interface is in core/motions/Motion.hpp).
/// A new motion is its file there and one line in WallMotionList below. WallMotion holds any
/// one of them (or two prescribed ones composed), and dispatches to it by its index in the list:
/// the case file's types, the device kinematics, the free-spin state and its checkpoint follow.

#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

#include "core/motions/AxisRotation.hpp"
#include "core/motions/Fixed.hpp"
#include "core/motions/FreeSpin.hpp"
#include "core/motions/Gyration.hpp"
#include "core/motions/GyrationWithFreeSpin.hpp"
#include "core/motions/Translation.hpp"

namespace oredem {

/// \brief A list of motion types.
template <class... Ms>
struct MotionList {
  static constexpr int size = sizeof...(Ms);
};

/// \brief Every motion a wall can have; the first (fixed) is the default.
using WallMotionList = MotionList<FixedMotion, Translation, AxisRotation, Gyration, FreeSpin, GyrationWithFreeSpin>;

namespace motion_detail {

/// \brief Storage for any one motion of a list (trivially copyable, as its members are).
template <class... Ms>
union Storage;
template <class M>
union Storage<M> {
  M head;
  KOKKOS_INLINE_FUNCTION Storage() : head() {}
};
template <class M, class N, class... Ms>
union Storage<M, N, Ms...> {
  M head;
  Storage<N, Ms...> tail;
  KOKKOS_INLINE_FUNCTION Storage() : head() {}
};

template <class L>
struct StorageOf;
template <class... Ms>
struct StorageOf<MotionList<Ms...>> {
  using type = Storage<Ms...>;
};

/// \brief The index of \p M in the list; -1 where it is not listed.
template <class M, class... Ms>
struct IndexOf;
template <class M>
struct IndexOf<M> {
  static constexpr int value = -1;
};
template <class M, class H, class... Ms>
struct IndexOf<M, H, Ms...> {
  static constexpr int value = std::is_same_v<M, H> ? 0 : (IndexOf<M, Ms...>::value < 0 ? -1 : 1 + IndexOf<M, Ms...>::value);
};
template <class M, class L>
struct IndexIn;
template <class M, class... Ms>
struct IndexIn<M, MotionList<Ms...>> {
  static constexpr int value = IndexOf<M, Ms...>::value;
};

/// \brief The member of index \p I.
template <int I, class S>
KOKKOS_INLINE_FUNCTION auto& get(S& s) {
  if constexpr (I == 0)
    return s.head;
  else
    return get<I - 1>(s.tail);
}

/// \brief Calls \p f with the member of index \p kind (0 <= kind < the list's size).
template <class M, class F>
KOKKOS_INLINE_FUNCTION decltype(auto) visit(int, const Storage<M>& s, F&& f) {
  return f(s.head);
}
template <class M, class N, class... Ms, class F>
KOKKOS_INLINE_FUNCTION decltype(auto) visit(int kind, const Storage<M, N, Ms...>& s, F&& f) {
  if (kind == 0) return f(s.head);
  return visit(kind - 1, s.tail, f);
}
template <class M, class F>
KOKKOS_INLINE_FUNCTION decltype(auto) visit(int, Storage<M>& s, F&& f) {
  return f(s.head);
}
template <class M, class N, class... Ms, class F>
KOKKOS_INLINE_FUNCTION decltype(auto) visit(int kind, Storage<M, N, Ms...>& s, F&& f) {
  if (kind == 0) return f(s.head);
  return visit(kind - 1, s.tail, f);
}

/// \brief Calls \p f(M{}) for each type of the list, in order (host).
template <class... Ms, class F>
void for_each_type(MotionList<Ms...>, F&& f) {
  (f(Ms{}), ...);
}

}  // namespace motion_detail

/// \brief Any one wall motion of WallMotionList, or two prescribed ones composed (trivially
/// copyable, so it lives in a device View). Prescribed motions run on the motion time tau =
/// t - start_time; before start_time the wall holds its tau = 0 pose at rest. A motion that is
/// not prescribed gets tau as it is (free spin ignores it: its state changes only through
/// advance_free_spin, which is the caller's to call, typically every step before the walls move).
struct WallMotion {
  using Storage = motion_detail::StorageOf<WallMotionList>::type;
  template <class M>
  static constexpr int index_of = motion_detail::IndexIn<M, WallMotionList>::value;

  int kind = 0;         ///< index in WallMotionList of the motion (composed: the inner one)
  int outer_kind = -1;  ///< composed: index of the motion that carries the inner one; else -1
  double start_time = 0;
  Storage motion;  ///< the motion; composed: the inner one, applied to the mesh first
  Storage outer;   ///< composed: the outer one

  /// \brief A wall moving by \p m from \p start_time on (ignored by motions that are not timed).
  template <class M>
  static WallMotion make(const M& m, double start_time = 0) {
    static_assert(index_of<M> >= 0, "a wall motion must be listed in WallMotionList (core/WallMotion.hpp)");
    WallMotion w;
    w.kind = index_of<M>;
    motion_detail::get<index_of<M>>(w.motion) = m;
    w.start_time = M::timed ? start_time : 0.0;
    return w;
  }
  static WallMotion fixed() { return {}; }

  KOKKOS_INLINE_FUNCTION bool composed() const { return outer_kind >= 0; }
  /// \brief Whether this is one motion of type \p M (not a composition).
  template <class M>
  bool holds() const {
    return !composed() && kind == index_of<M>;
  }
  /// \brief The motion of type \p M (composed: the inner one); throws std::logic_error where it is
  /// of another type.
  template <class M>
  const M& get() const {
    if (kind != index_of<M>) throw std::logic_error(std::string("WallMotion::get: the motion is not a ") + M::type);
    return motion_detail::get<index_of<M>>(motion);
  }
  /// \brief The outer motion of a composition, of type \p M; throws std::logic_error otherwise.
  template <class M>
  const M& get_outer() const {
    if (outer_kind != index_of<M>)
      throw std::logic_error(std::string("WallMotion::get_outer: the outer motion is not a ") + M::type);
    return motion_detail::get<index_of<M>>(outer);
  }

  /// \brief Whether the motion of index \p kind is prescribed (one that compose() accepts).
  static bool prescribed(int kind) {
    bool p = false;
    int k = 0;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) { p = p || (k++ == kind && decltype(m)::prescribed); });
    return p;
  }
  /// \brief The case file's name of the motion of index \p kind.
  static const char* type_name(int kind) {
    const char* name = "";
    int k = 0;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) {
      if (k++ == kind) name = decltype(m)::type;
    });
    return name;
  }
  /// \brief The case file's motion types, in the list's order.
  static std::vector<std::string> type_names() {
    std::vector<std::string> names;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) { names.push_back(decltype(m)::type); });
    return names;
  }

  /// \brief \p a, then \p b: world = b(t) o a(t) o mesh (e.g. a rotor turning about its own axis,
  /// \p a, on a frame that moves, \p b). Both must be prescribed motions, not compositions,
  /// started at the same time; the result starts at their start time. Throws
  /// std::invalid_argument otherwise (a free spin composes only with a gyration, as
  /// gyration_free_spin).
  static WallMotion compose(const WallMotion& a, const WallMotion& b) {
    if (a.composed() || b.composed() || !prescribed(a.kind) || !prescribed(b.kind))
      throw std::invalid_argument(
          "only prescribed motions compose (translation, rotation, gyration; a free spin composes with a gyration "
          "as gyration_free_spin)");
    if (a.start_time != b.start_time) throw std::invalid_argument("the two composed motions must start at the same time");
    WallMotion m = a;
    m.outer_kind = b.kind;
    m.outer = b.motion;
    return m;
  }

  /// \brief Reads the motion of case-file type \p type from \p in (host): the list's types, each
  /// by its own read(). \p start_time is given to timed motions. Throws std::invalid_argument
  /// for an unknown type; the reader raises the errors in the keys.
  static WallMotion read(const std::string& type, const MotionReader& in, double start_time) {
    WallMotion w;
    bool found = false;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) {
      using M = decltype(m);
      if (found || type != M::type) return;
      found = true;
      w = make(M::read(in), start_time);
    });
    if (!found) throw std::invalid_argument("unknown wall motion type '" + type + "'");
    return w;
  }
  /// \brief The case keys of type \p type besides `type` (start_time where it is timed).
  static std::vector<std::string> keys(const std::string& type) {
    std::vector<std::string> keys;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) {
      using M = decltype(m);
      if (type != M::type) return;
      keys = M::keys();
      if (M::timed) keys.push_back("start_time");
    });
    return keys;
  }
  /// \brief Whether the motion of case-file type \p type is prescribed (may be composed).
  static bool prescribed_type(const std::string& type) {
    bool p = false;
    motion_detail::for_each_type(WallMotionList{}, [&](auto m) {
      if (type == decltype(m)::type) p = decltype(m)::prescribed;
    });
    return p;
  }

  /// \brief True for a motion with a free-spin state.
  KOKKOS_INLINE_FUNCTION bool has_free_spin() const {
    return motion_detail::visit(kind, motion, [](const auto& m) { return std::decay_t<decltype(m)>::free_spin; });
  }
  /// \brief Advances the free-spin state (no-op for the other motions).
  KOKKOS_INLINE_FUNCTION void advance_free_spin(double torque_about_axis, double dt) {
    motion_detail::visit(kind, motion, [&](auto& m) {
      if constexpr (std::decay_t<decltype(m)>::free_spin) m.spin_state().advance(torque_about_axis, dt);
    });
  }
  /// \brief The free-spin state (a default FreeSpin for motions without one: what a checkpoint
  /// stores for every wall).
  KOKKOS_INLINE_FUNCTION FreeSpin spin_state() const {
    FreeSpin s;
    motion_detail::visit(kind, motion, [&](const auto& m) {
      if constexpr (std::decay_t<decltype(m)>::free_spin) s = m.spin_state();
    });
    return s;
  }
  /// \brief Sets the free-spin state; throws std::logic_error for a motion without one.
  void set_spin_state(const FreeSpin& s) {
    if (!has_free_spin()) throw std::logic_error("WallMotion::set_spin_state: the motion has no free spin");
    assign_spin_state(s);
  }
  /// \brief set_spin_state without the check (a no-op for motions without free spin).
  KOKKOS_INLINE_FUNCTION void assign_spin_state(const FreeSpin& s) {
    motion_detail::visit(kind, motion, [&](auto& m) {
      if constexpr (std::decay_t<decltype(m)>::free_spin) m.spin_state() = s;
    });
  }

  KOKKOS_INLINE_FUNCTION RigidKinematics kinematics(double t) const {
    const double tau0 = t - start_time;
    const bool started = tau0 >= 0;
    const double tau = started ? tau0 : 0.0;
    bool held = true;  // a prescribed motion before its start: its tau = 0 pose, at rest
    RigidKinematics k = motion_detail::visit(kind, motion, [&](const auto& m) {
      if constexpr (std::decay_t<decltype(m)>::prescribed) {
        return m.kinematics(tau);
      } else {
        held = false;
        return m.kinematics(tau0);
      }
    });
    if (composed())
      k = compose_kinematics(k, motion_detail::visit(outer_kind, outer, [&](const auto& m) { return m.kinematics(tau); }));
    if (held && !started) {
      k.omega = Vec3{};
      k.origin_velocity = Vec3{};
    }
    return k;
  }
  KOKKOS_INLINE_FUNCTION Pose pose(double t) const { return kinematics(t).pose; }
  KOKKOS_INLINE_FUNCTION Vec3 velocity_at(const Vec3& p, double t) const { return kinematics(t).velocity_at(p); }

  /// \brief The world line of the free-spin axis at time t (point and unit direction): torques
  /// about it drive advance_free_spin. Zero direction for motions without free spin.
  KOKKOS_INLINE_FUNCTION void spin_axis(double t, Vec3& point, Vec3& direction) const {
    point = Vec3{};
    direction = Vec3{};
    motion_detail::visit(kind, motion, [&](const auto& m) {
      if constexpr (std::decay_t<decltype(m)>::free_spin) m.spin_axis(t - start_time, point, direction);
    });
  }
};

static_assert(std::is_trivially_copyable_v<WallMotion>, "a wall motion is copied to the device as bytes");

/// \brief When a wall takes part in contacts: on_time <= t < off_time (the hexagonal ring of
/// the bed tests is switched off 5 ms before impact; a plate removed between drops).
struct ActiveWindow {
  double on_time;
  double off_time;
  KOKKOS_INLINE_FUNCTION bool active(double t) const { return on_time <= t && t < off_time; }
};

}  // namespace oredem
