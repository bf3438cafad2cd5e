cmake_minimum_required(VERSION 3.21)  # IMPORTED_TARGETS
project(wbc_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

set(interface_deps builtin_interfaces std_msgs geometry_msgs diagnostic_msgs action_msgs)
foreach(dep IN LISTS interface_deps)
  find_package(${dep} REQUIRED)
endforeach()

rosidl_generate_interfaces(${PROJECT_NAME}
  "msg/LevelStorage.msg"
  "msg/StorageFunctions.msg"
  "msg/TaskState.msg"
  "msg/HierarchyState.msg"
  "msg/TaskSpec.msg"
  "msg/LevelSpec.msg"
  "msg/HierarchySpec.msg"
  "msg/CartesianTrajectoryPoint.msg"
  "msg/CartesianTrajectory.msg"
  "srv/SetHierarchy.srv"
  "action/ExecuteTask.action"
  DEPENDENCIES ${interface_deps}
)

# Workaround for the ROS 2 Jazzy PyPI wheels (DESIGN.md §6): the exported CMake targets
# `<pkg>::<pkg>__rosidl_generator_py` of the wheels' message packages name the include directories
# of the machine the wheels were built on (/opt/python/cp311-cp311/...), which do not exist here,
# so CMake's generate step fails. Point every such imported target -- the direct dependencies and
# the ones rosidl_generate_interfaces found transitively (service_msgs, unique_identifier_msgs,
# ...) -- at this interpreter's Python and NumPy headers. On a system ROS install the exported
# paths are valid, and rewriting them to the same interpreter's headers changes nothing.
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module NumPy)
get_directory_property(imported_targets IMPORTED_TARGETS)
foreach(target IN LISTS imported_targets)
  if(target MATCHES "__rosidl_generator_py$")
    set_target_properties(${target} PROPERTIES
      INTERFACE_INCLUDE_DIRECTORIES "${Python3_INCLUDE_DIRS};${Python3_NumPy_INCLUDE_DIRS}")
  endif()
endforeach()

ament_export_dependencies(rosidl_default_runtime)
ament_package()
