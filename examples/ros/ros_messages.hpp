#pragma once
// The ROS 1 messages the nodes of examples/ros use, in a form that compiles
// as C++20.
//
// ROS 1's generated message headers (gencpp, as Debian ships them) spell the
// allocators of their string and array fields as
// `ContainerAllocator::template rebind<T>::other`, and std::allocator lost
// `rebind` in C++20, so `geometry_msgs::PoseStamped` (which is
// `PoseStamped_<std::allocator<void>>`) does not compile there. The message
// templates take their allocator as a parameter, though, and every trait
// (type name, MD5 sum, definition, serialisation) is defined for any
// allocator: instantiated with MessageAllocator below, which has `rebind` and
// allocates with std::allocator, they are the same messages on the wire.
// String fields are then std::basic_string with that allocator: convert with
// to_std() and from_std().

#include <cstddef>
#include <memory>
#include <string>
#include <string_view>

#include <geometry_msgs/Point.h>
#include <geometry_msgs/Point32.h>
#include <geometry_msgs/PointStamped.h>
#include <geometry_msgs/PolygonStamped.h>
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Quaternion.h>
#include <rosgraph_msgs/Clock.h>
#include <std_msgs/String.h>

namespace abt_ros {

/// std::allocator with the pre-C++20 `rebind` member that gencpp needs.
template <class T>
struct MessageAllocator {
  using value_type = T;
  template <class U>
  struct rebind {
    using other = MessageAllocator<U>;
  };

  MessageAllocator() noexcept = default;
  template <class U>
  MessageAllocator(const MessageAllocator<U>& /*other*/) noexcept {}  // NOLINT: implicit

  [[nodiscard]] T* allocate(std::size_t n) { return std::allocator<T>{}.allocate(n); }
  void deallocate(T* p, std::size_t n) noexcept { std::allocator<T>{}.deallocate(p, n); }

  template <class U>
  friend bool operator==(const MessageAllocator& /*a*/, const MessageAllocator<U>& /*b*/) noexcept {
    return true;
  }
};

using Alloc = MessageAllocator<void>;
using Clock = rosgraph_msgs::Clock_<Alloc>;
using Point = geometry_msgs::Point_<Alloc>;
using Point32 = geometry_msgs::Point32_<Alloc>;
using PointStamped = geometry_msgs::PointStamped_<Alloc>;
using PolygonStamped = geometry_msgs::PolygonStamped_<Alloc>;
using PoseStamped = geometry_msgs::PoseStamped_<Alloc>;
using Quaternion = geometry_msgs::Quaternion_<Alloc>;
using String = std_msgs::String_<Alloc>;
using MessageString = std::basic_string<char, std::char_traits<char>, MessageAllocator<char>>;

inline std::string to_std(const MessageString& s) { return {s.begin(), s.end()}; }
inline MessageString from_std(std::string_view s) { return {s.begin(), s.end()}; }

}  // namespace abt_ros
