# Labelled development set for the nifti_dialogue interpreter (utterance + optional click + optional
# selection, interpreted against a knowledge snapshot). Written from the specification, independently of
# the held-out set. Only the LAST turn of a `turns` case is checked; earlier turns are the conversation.
#
# Geometry (REP 103). For a robot at (rx, ry) with yaw t, an object at (x, y) is
#   ahead = cos(t)(x-rx) + sin(t)(y-ry),   left = -sin(t)(x-rx) + cos(t)(y-ry)   (left > 0: on its left)
#   dist  = hypot(x-rx, y-ry)
#
# one_blue_car: A single blue car; robot facing east (yaw 0), exploring.
#   robot (5.0, 1.0) yaw 0.0000 rad, cos +1.000, sin +0.000; region 2; start region 1
#   car_1        blue    map (  8.00,   1.00)  ahead  +3.00  left  +0.00  dist  3.00  (ahead, on the axis), region 2
#
# red_yellow_container: A red and a yellow car plus a blue container; robot facing north (yaw pi/2); the plan goto_node 6 was cancelled (interrupted), so a bare 'resume' re-posts it.
#   robot (2.0, 3.0) yaw 1.5708 rad, cos +0.000, sin +1.000; region 2; start region 1
#   car_1        red     map ( -3.00,   6.00)  ahead  +3.00  left  +5.00  dist  5.83  (ahead, left), region 5
#   car_2        yellow  map (  6.00,   3.50)  ahead  +0.50  left  -4.00  dist  4.03  (ahead, right), region 3
#   container_1  blue    map (  0.00,   9.00)  ahead  +6.00  left  +2.00  dist  6.32  (ahead, left), region 4
#     car_1 - container_1: 4.24 m
#     car_2 - container_1: 8.14 m
#
# three_cars_two_white: Three cars (two white, one black) and two containers; robot facing WEST (yaw pi): north of the robot (larger y) is on its RIGHT, south on its LEFT.
#   robot (10.0, 5.0) yaw 3.1416 rad, cos -1.000, sin +0.000; region 3; start region 1
#   car_1        white   map (  8.00,  10.00)  ahead  +2.00  left  -5.00  dist  5.39  (ahead, right), region 4
#   car_2        black   map ( 14.00,   4.50)  ahead  -4.00  left  +0.50  dist  4.03  (behind, left), region 1
#   car_3        white   map (  6.00,  -1.00)  ahead  +4.00  left  +6.00  dist  7.21  (ahead, left), region 5
#   container_1  orange  map ( 11.00,  12.00)  ahead  -1.00  left  -7.00  dist  7.07  (behind, right), region 4
#   container_2  blue    map (  1.00,   4.00)  ahead  +9.00  left  +1.00  dist  9.06  (ahead, left), region 6
#     car_1 - container_1: 3.61 m
#     car_1 - container_2: 9.22 m
#     car_2 - container_1: 8.08 m
#     car_2 - container_2: 13.01 m
#     car_3 - container_1: 13.93 m
#     car_3 - container_2: 7.07 m
#
# nothing_found: Nothing found yet, four regions, no plan (idle).
#   robot (1.0, 4.0) yaw 2.0000 rad, cos -0.416, sin +0.909; region 4; start region 1
#
# big_site: 22 regions, ids 1..40 not contiguous (no 4, 6, 9, 13, 16, 18, 20, 23, 24, 26, 27, 29, 32, 34, 35, 37, 38, 39, 41+); robot facing SOUTH (yaw -pi/2): east (larger x) is on its LEFT, west on its RIGHT; start region 3.
#   robot (20.0, 15.0) yaw -1.5708 rad, cos +0.000, sin -1.000; region 21; start region 3
#   car_1        green   map ( 26.00,  12.00)  ahead  +3.00  left  +6.00  dist  6.71  (ahead, left), region 17
#   car_2        grey    map ( 16.00,  13.00)  ahead  +2.00  left  -4.00  dist  4.47  (ahead, right), region 22
#   container_1  red     map ( 26.50,   9.50)  ahead  +5.50  left  +6.50  dist  8.51  (ahead, left), region 17
#   container_2  yellow  map ( 20.50,  20.00)  ahead  -5.00  left  +0.50  dist  5.02  (behind, left), region 30
#     car_1 - container_1: 2.55 m
#     car_1 - container_2: 9.71 m
#     car_2 - container_1: 11.07 m
#     car_2 - container_2: 8.32 m
#
# yard_failed_plan: Three containers (two yellow, one blue) and one red car; robot facing north-east (yaw pi/4); the plan visit_node 14 capacity failed, so a bare 'resume' re-posts it.
#   robot (-3.0, -4.0) yaw 0.7854 rad, cos +0.707, sin +0.707; region 10; start region 10
#   container_1  yellow  map (  3.00,  -6.00)  ahead  +2.83  left  -5.66  dist  6.32  (ahead, right), region 11
#   container_2  yellow  map ( -7.00,   1.00)  ahead  +0.71  left  +6.36  dist  6.40  (ahead, left), region 12
#   container_3  blue    map (  8.50,   3.00)  ahead +13.08  left  -3.18  dist 13.46  (ahead, right), region 14
#   car_1        red     map ( -6.00,   3.00)  ahead  +2.83  left  +7.07  dist  7.62  (ahead, left), region 12
#     container_1 - car_1: 12.73 m
#     container_2 - car_1: 2.24 m
#     container_3 - car_1: 14.50 m
#
# Ordinals follow the number in the id (car_1 found before car_2). Expected arguments are strings:
# regions "5", metres and coordinates as repr(round(value, 2)).

kbs:
  one_blue_car:
    robot: {x: 5.0, y: 1.0, yaw: 0.0, region: 2}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 20.0}
      - {id: 2, x: 6.0, y: 0.0, area: 18.5}
      - {id: 3, x: 6.0, y: 6.0, area: 25.0}
      - {id: 4, x: 0.0, y: 6.0, area: 12.0}
      - {id: 5, x: 12.0, y: 3.0, area: 30.0}
    objects:
      - {id: car_1, type: car, color: blue, x: 8.0, y: 1.0, yaw: 0.0, region: 2}
    plan: {task: "explore", arguments: [], state: "running"}
  red_yellow_container:
    robot: {x: 2.0, y: 3.0, yaw: 1.5707963267948966, region: 2}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 15.0}
      - {id: 2, x: 2.0, y: 3.0, area: 20.0}
      - {id: 3, x: 8.0, y: 3.0, area: 22.0}
      - {id: 4, x: 2.0, y: 9.0, area: 16.0}
      - {id: 5, x: -4.0, y: 6.0, area: 14.0}
      - {id: 6, x: 8.0, y: 9.0, area: 30.0}
    objects:
      - {id: car_1, type: car, color: red, x: -3.0, y: 6.0, yaw: 0.0, region: 5}
      - {id: car_2, type: car, color: yellow, x: 6.0, y: 3.5, yaw: 1.57, region: 3}
      - {id: container_1, type: container, color: blue, x: 0.0, y: 9.0, yaw: 0.0, region: 4}
    plan: {task: "goto_node", arguments: ["6"], state: "cancelled"}
  three_cars_two_white:
    robot: {x: 10.0, y: 5.0, yaw: 3.141592653589793, region: 3}
    start_region: 1
    regions:
      - {id: 1, x: 16.0, y: 5.0, area: 20.0}
      - {id: 2, x: 14.0, y: 9.0, area: 15.0}
      - {id: 3, x: 10.0, y: 5.0, area: 18.0}
      - {id: 4, x: 8.0, y: 11.0, area: 24.0}
      - {id: 5, x: 5.0, y: 0.0, area: 22.0}
      - {id: 6, x: 1.0, y: 5.0, area: 30.0}
      - {id: 7, x: 14.0, y: 1.0, area: 12.0}
    objects:
      - {id: car_1, type: car, color: white, x: 8.0, y: 10.0, yaw: 0.0, region: 4}
      - {id: car_2, type: car, color: black, x: 14.0, y: 4.5, yaw: 3.14, region: 1}
      - {id: car_3, type: car, color: white, x: 6.0, y: -1.0, yaw: 0.5, region: 5}
      - {id: container_1, type: container, color: orange, x: 11.0, y: 12.0, yaw: 0.0, region: 4}
      - {id: container_2, type: container, color: blue, x: 1.0, y: 4.0, yaw: 0.0, region: 6}
    plan: {task: "goto_node", arguments: ["6"], state: "running"}
  nothing_found:
    robot: {x: 1.0, y: 4.0, yaw: 2.0, region: 4}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 16.0}
      - {id: 2, x: 5.0, y: 0.0, area: 20.0}
      - {id: 3, x: 5.0, y: 5.0, area: 14.0}
      - {id: 4, x: 0.0, y: 5.0, area: 18.0}
    objects: []
    plan: {task: "", arguments: [], state: ""}
  big_site:
    robot: {x: 20.0, y: 15.0, yaw: -1.5707963267948966, region: 21}
    start_region: 3
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 17.5}
      - {id: 2, x: 5.0, y: 0.0, area: 24.5}
      - {id: 3, x: 10.0, y: 0.0, area: 31.5}
      - {id: 5, x: 15.0, y: 0.0, area: 22.5}
      - {id: 7, x: 5.0, y: 5.0, area: 13.5}
      - {id: 8, x: 10.0, y: 5.0, area: 20.5}
      - {id: 10, x: 15.0, y: 5.0, area: 11.5}
      - {id: 11, x: 20.0, y: 5.0, area: 18.5}
      - {id: 12, x: 10.0, y: 10.0, area: 25.5}
      - {id: 14, x: 15.0, y: 10.0, area: 16.5}
      - {id: 15, x: 20.0, y: 10.0, area: 23.5}
      - {id: 17, x: 25.0, y: 10.0, area: 14.5}
      - {id: 19, x: 30.0, y: 10.0, area: 28.5}
      - {id: 21, x: 20.0, y: 15.0, area: 19.5}
      - {id: 22, x: 15.0, y: 15.0, area: 26.5}
      - {id: 25, x: 25.0, y: 15.0, area: 24.5}
      - {id: 28, x: 30.0, y: 15.0, area: 22.5}
      - {id: 30, x: 20.0, y: 20.0, area: 13.5}
      - {id: 31, x: 25.0, y: 20.0, area: 20.5}
      - {id: 33, x: 15.0, y: 20.0, area: 11.5}
      - {id: 36, x: 10.0, y: 20.0, area: 32.5}
      - {id: 40, x: 30.0, y: 20.0, area: 14.5}
    objects:
      - {id: car_1, type: car, color: green, x: 26.0, y: 12.0, yaw: 0.0, region: 17}
      - {id: car_2, type: car, color: grey, x: 16.0, y: 13.0, yaw: -1.2, region: 22}
      - {id: container_1, type: container, color: red, x: 26.5, y: 9.5, yaw: 0.0, region: 17}
      - {id: container_2, type: container, color: yellow, x: 20.5, y: 20.0, yaw: 0.3, region: 30}
    plan: {task: "visit_graph", arguments: [], state: "running"}
  yard_failed_plan:
    robot: {x: -3.0, y: -4.0, yaw: 0.7853981633974483, region: 10}
    start_region: 10
    regions:
      - {id: 10, x: -3.0, y: -4.0, area: 26.0}
      - {id: 11, x: 2.5, y: -5.5, area: 17.5}
      - {id: 12, x: -6.0, y: 2.0, area: 21.0}
      - {id: 13, x: 2.0, y: 1.0, area: 9.5}
      - {id: 14, x: 9.0, y: 3.0, area: 33.0}
    objects:
      - {id: container_1, type: container, color: yellow, x: 3.0, y: -6.0, yaw: 0.0, region: 11}
      - {id: container_2, type: container, color: yellow, x: -7.0, y: 1.0, yaw: 0.0, region: 12}
      - {id: container_3, type: container, color: blue, x: 8.5, y: 3.0, yaw: 0.0, region: 14}
      - {id: car_1, type: car, color: red, x: -6.0, y: 3.0, yaw: 0.0, region: 12}
    plan: {task: "visit_node", arguments: ["14", "capacity"], state: "failed"}

cases:

  # ---- single tasks ------------------------------------------------------------------------------
  - kb: one_blue_car
    utterance: "go to the car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: one_blue_car
    utterance: "approach the blue vehicle"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: one_blue_car
    utterance: "please go behind the car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "back"]}
  - kb: one_blue_car
    utterance: "go to the front of the automobile"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "front"]}
  - kb: one_blue_car
    utterance: "drive to the left side of the car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "left"]}
  - kb: one_blue_car
    utterance: "could you go to the right of the blue car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "right"]}
  # 'object' = any type; only one object is known
  - kb: one_blue_car
    utterance: "go to the object"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: one_blue_car
    utterance: "go to room 3"
    expect: {kind: "task", task: "goto_node", arguments: ["3"]}
  - kb: one_blue_car
    utterance: "robot, drive to region four"
    expect: {kind: "task", task: "goto_node", arguments: ["4"]}
  - kb: one_blue_car
    utterance: "visit room 5"
    expect: {kind: "task", task: "visit_node", arguments: ["5", "distance"]}
  - kb: one_blue_car
    utterance: "visit area 3 along the widest passages"
    expect: {kind: "task", task: "visit_node", arguments: ["3", "capacity"]}
  - kb: one_blue_car
    utterance: "go back"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: one_blue_car
    utterance: "go home"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: one_blue_car
    utterance: "move forward two metres"
    expect: {kind: "task", task: "move", arguments: ["forward", "2.0"]}
  - kb: one_blue_car
    utterance: "back up"
    expect: {kind: "task", task: "move", arguments: ["back", "1.0"]}
  - kb: one_blue_car
    utterance: "go left"
    expect: {kind: "task", task: "move", arguments: ["left", "1.0"]}
  - kb: one_blue_car
    utterance: "move half a metre to the right"
    expect: {kind: "task", task: "move", arguments: ["right", "0.5"]}
  # exactly the 5 m limit: allowed
  - kb: one_blue_car
    utterance: "go ahead five metres"
    expect: {kind: "task", task: "move", arguments: ["forward", "5.0"]}
  - kb: one_blue_car
    utterance: "explore"
    expect: {kind: "task", task: "explore", arguments: []}
  # 'continue exploring' is the task explore, not a resume
  - kb: one_blue_car
    utterance: "continue exploring"
    expect: {kind: "task", task: "explore", arguments: []}
  - kb: one_blue_car
    utterance: "visit all the rooms"
    expect: {kind: "task", task: "visit_graph", arguments: []}
  - kb: one_blue_car
    utterance: "go here"
    point: [7.25, 3.5]
    expect: {kind: "task", task: "go_here", arguments: ["7.25", "3.5"]}
  # 'it' = car_1 mentioned in the query
  - kb: one_blue_car
    turns:
      - {utterance: "where is the blue car"}
      - {utterance: "go behind it"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "back"]}
  - kb: red_yellow_container
    utterance: "go to the red car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    utterance: "approach the yellow truck"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    utterance: "go to the container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_1"]}
  - kb: red_yellow_container
    utterance: "go behind the box"
    expect: {kind: "task", task: "approach_object", arguments: ["container_1", "back"]}
  # car_1-container_1 4.24 m, car_2-container_1 8.14 m
  - kb: red_yellow_container
    utterance: "go to the car near the container"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # car_2 left=-4.0
  - kb: red_yellow_container
    utterance: "go to the car on your right"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  # car_1 left=+5.0
  - kb: red_yellow_container
    utterance: "drive to the car on your left"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # 4.03 m vs 5.83 m
  - kb: red_yellow_container
    utterance: "go to the closest car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    utterance: "go to the farthest vehicle"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    utterance: "go to the second car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    utterance: "go to the car in room 5"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    utterance: "visit room 6 taking the safest route"
    expect: {kind: "task", task: "visit_node", arguments: ["6", "capacity"]}
  - kb: red_yellow_container
    utterance: "go to room 6 by the widest path"
    expect: {kind: "task", task: "visit_node", arguments: ["6", "capacity"]}
  - kb: red_yellow_container
    utterance: "go to room 4 by the shortest path"
    expect: {kind: "task", task: "visit_node", arguments: ["4", "distance"]}
  - kb: red_yellow_container
    utterance: "return to the start"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: red_yellow_container
    utterance: "go to the left of the selected object"
    selected: container_1
    expect: {kind: "task", task: "approach_object", arguments: ["container_1", "left"]}
  - kb: red_yellow_container
    utterance: "go behind it"
    selected: car_2
    expect: {kind: "task", task: "approach_object", arguments: ["car_2", "back"]}
  - kb: red_yellow_container
    utterance: "move ahead 1.5 metres"
    expect: {kind: "task", task: "move", arguments: ["forward", "1.5"]}
  - kb: red_yellow_container
    utterance: "could you please move back a bit"
    expect: {kind: "task", task: "move", arguments: ["back", "1.0"]}
  - kb: red_yellow_container
    utterance: "go there"
    point: [4.0, -1.333]
    expect: {kind: "task", task: "go_here", arguments: ["4.0", "-1.33"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the red car"}
      - {utterance: "stop"}
      - {utterance: "go in front of it"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "front"]}
  - kb: three_cars_two_white
    utterance: "go to the black car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  # car_2 ahead=-4.0
  - kb: three_cars_two_white
    utterance: "go to the car behind you"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  # yaw pi: car_1 (north of robot) left=-5.0
  - kb: three_cars_two_white
    utterance: "go to the car on your right"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # car_3 left=+6.0
  - kb: three_cars_two_white
    utterance: "go to the white car on your left"
    expect: {kind: "task", task: "approach_object", arguments: ["car_3"]}
  - kb: three_cars_two_white
    utterance: "go to the second white car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_3"]}
  - kb: three_cars_two_white
    utterance: "go to the third car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_3"]}
  # 7.07 m vs 9.06 m
  - kb: three_cars_two_white
    utterance: "go to the nearest container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_1"]}
  # container_2 ahead=+9.0; container_1 is behind-right (ahead=-1.0)
  - kb: three_cars_two_white
    utterance: "go to the container in front of you"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: three_cars_two_white
    utterance: "go to the white car near the orange container"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: three_cars_two_white
    utterance: "go to the front of the blue box"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2", "front"]}
  - kb: three_cars_two_white
    utterance: "go behind the black van"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2", "back"]}
  - kb: three_cars_two_white
    utterance: "go home"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: three_cars_two_white
    utterance: "tour the whole map"
    expect: {kind: "task", task: "visit_graph", arguments: []}
  - kb: three_cars_two_white
    utterance: "move right three meters"
    expect: {kind: "task", task: "move", arguments: ["right", "3.0"]}
  - kb: three_cars_two_white
    utterance: "reverse"
    expect: {kind: "task", task: "move", arguments: ["back", "1.0"]}
  - kb: three_cars_two_white
    utterance: "go to room 7"
    expect: {kind: "task", task: "goto_node", arguments: ["7"]}
  - kb: three_cars_two_white
    utterance: "search the area"
    expect: {kind: "task", task: "explore", arguments: []}
  - kb: three_cars_two_white
    utterance: "go to this one"
    selected: car_1
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "where is the orange container"}
      - {utterance: "go to the left of that one"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_1", "left"]}
  - kb: three_cars_two_white
    utterance: "drive to this point"
    point: [6.789, 2.0]
    expect: {kind: "task", task: "go_here", arguments: ["6.79", "2.0"]}
  - kb: nothing_found
    utterance: "explore the area and tell me what you find"
    expect: {kind: "task", task: "explore", arguments: []}
  - kb: nothing_found
    utterance: "look around"
    expect: {kind: "task", task: "explore", arguments: []}
  - kb: nothing_found
    utterance: "go to room two"
    expect: {kind: "task", task: "goto_node", arguments: ["2"]}
  - kb: nothing_found
    utterance: "visit region 3 along the widest passages"
    expect: {kind: "task", task: "visit_node", arguments: ["3", "capacity"]}
  - kb: nothing_found
    utterance: "move forward 1 m"
    expect: {kind: "task", task: "move", arguments: ["forward", "1.0"]}
  - kb: nothing_found
    utterance: "go straight ahead four metres"
    expect: {kind: "task", task: "move", arguments: ["forward", "4.0"]}
  - kb: nothing_found
    utterance: "come back"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: nothing_found
    utterance: "visit every region"
    expect: {kind: "task", task: "visit_graph", arguments: []}
  - kb: nothing_found
    utterance: "go to node 3"
    expect: {kind: "task", task: "goto_node", arguments: ["3"]}
  - kb: nothing_found
    utterance: "continue exploring"
    expect: {kind: "task", task: "explore", arguments: []}
  # stop combined with a task is the task
  - kb: nothing_found
    utterance: "stop and go to room 2"
    expect: {kind: "task", task: "goto_node", arguments: ["2"]}
  - kb: nothing_found
    utterance: "go here"
    point: [2.5, 2.5]
    expect: {kind: "task", task: "go_here", arguments: ["2.5", "2.5"]}
  - kb: big_site
    utterance: "go to area twelve"
    expect: {kind: "task", task: "goto_node", arguments: ["12"]}
  - kb: big_site
    utterance: "please go to room thirty one"
    expect: {kind: "task", task: "goto_node", arguments: ["31"]}
  - kb: big_site
    utterance: "head to zone forty"
    expect: {kind: "task", task: "goto_node", arguments: ["40"]}
  - kb: big_site
    utterance: "visit region thirty three"
    expect: {kind: "task", task: "visit_node", arguments: ["33", "distance"]}
  # yaw -pi/2: car_1 (east) left=+6.0
  - kb: big_site
    utterance: "go to the car on your left"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # car_2 (west) left=-4.0
  - kb: big_site
    utterance: "go to the vehicle on your right"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  # container_2 ahead=-5.0
  - kb: big_site
    utterance: "go to the container behind you"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: big_site
    utterance: "go to the car near the red container"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: big_site
    utterance: "go to the back of the grey car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_2", "back"]}
  - kb: big_site
    utterance: "go to the right side of the yellow crate"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2", "right"]}
  - kb: big_site
    utterance: "go to the first container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_1"]}
  - kb: big_site
    utterance: "go to the container in area thirty"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: big_site
    utterance: "make a tour of all the regions"
    expect: {kind: "task", task: "visit_graph", arguments: []}
  - kb: big_site
    utterance: "move left two metres"
    expect: {kind: "task", task: "move", arguments: ["left", "2.0"]}
  - kb: big_site
    utterance: "go back two metres"
    expect: {kind: "task", task: "move", arguments: ["back", "2.0"]}
  - kb: big_site
    utterance: "return to the start"
    expect: {kind: "task", task: "goto_node", arguments: ["3"]}
  - kb: yard_failed_plan
    utterance: "go to the blue container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_3"]}
  - kb: yard_failed_plan
    utterance: "go to the car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # 2.24 m vs 12.73 m and 14.50 m
  - kb: yard_failed_plan
    utterance: "go to the container near the car"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  # container_1 left=-5.66
  - kb: yard_failed_plan
    utterance: "go to the yellow container on your right"
    expect: {kind: "task", task: "approach_object", arguments: ["container_1"]}
  - kb: yard_failed_plan
    utterance: "go to the farthest container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_3"]}
  - kb: yard_failed_plan
    utterance: "go to the second yellow container"
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: yard_failed_plan
    utterance: "go in front of the red car"
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "front"]}
  - kb: yard_failed_plan
    utterance: "visit room 14"
    expect: {kind: "task", task: "visit_node", arguments: ["14", "distance"]}
  - kb: yard_failed_plan
    utterance: "go back"
    expect: {kind: "task", task: "goto_node", arguments: ["10"]}
  - kb: yard_failed_plan
    utterance: "explore the area"
    expect: {kind: "task", task: "explore", arguments: []}
  - kb: yard_failed_plan
    utterance: "move forward 2.5 m"
    expect: {kind: "task", task: "move", arguments: ["forward", "2.5"]}
  - kb: yard_failed_plan
    utterance: "approach the selected object"
    selected: container_2
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}

  # ---- sequences ---------------------------------------------------------------------------------
  - kb: one_blue_car
    utterance: "go to the car and then come back"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_1"]}, {task: "goto_node", arguments: ["1"]}]}
  - kb: one_blue_car
    utterance: "explore the area, then return to the start"
    expect: {kind: "sequence", tasks: [{task: "explore", arguments: []}, {task: "goto_node", arguments: ["1"]}]}
  - kb: one_blue_car
    utterance: "go to room 3 and then go to room 4"
    expect: {kind: "sequence", tasks: [{task: "goto_node", arguments: ["3"]}, {task: "goto_node", arguments: ["4"]}]}
  - kb: one_blue_car
    utterance: "go behind the blue car, then move left two metres"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_1", "back"]}, {task: "move", arguments: ["left", "2.0"]}]}
  - kb: one_blue_car
    utterance: "visit room 5 along the widest passages and after that go home"
    expect: {kind: "sequence", tasks: [{task: "visit_node", arguments: ["5", "capacity"]}, {task: "goto_node", arguments: ["1"]}]}
  - kb: one_blue_car
    utterance: "go here and then come back"
    point: [3.5, -2.0]
    expect: {kind: "sequence", tasks: [{task: "go_here", arguments: ["3.5", "-2.0"]}, {task: "goto_node", arguments: ["1"]}]}
  - kb: red_yellow_container
    utterance: "go to the red car, then go to the yellow car"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_1"]}, {task: "approach_object", arguments: ["car_2"]}]}
  - kb: red_yellow_container
    utterance: "go to the container and then go to the car in room 3"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["container_1"]}, {task: "approach_object", arguments: ["car_2"]}]}
  - kb: red_yellow_container
    utterance: "drive to room 6, go to room 4, then come back"
    expect: {kind: "sequence", tasks: [{task: "goto_node", arguments: ["6"]}, {task: "goto_node", arguments: ["4"]}, {task: "goto_node", arguments: ["1"]}]}
  - kb: red_yellow_container
    utterance: "go to the front of the yellow car and after that explore"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_2", "front"]}, {task: "explore", arguments: []}]}
  - kb: three_cars_two_white
    utterance: "go to the black car, then go to the orange container, then return to the start"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_2"]}, {task: "approach_object", arguments: ["container_1"]}, {task: "goto_node", arguments: ["1"]}]}
  - kb: three_cars_two_white
    utterance: "back up a little and then go to room 7"
    expect: {kind: "sequence", tasks: [{task: "move", arguments: ["back", "1.0"]}, {task: "goto_node", arguments: ["7"]}]}
  - kb: three_cars_two_white
    utterance: "go to the farthest car and then visit all the rooms"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_3"]}, {task: "visit_graph", arguments: []}]}
  - kb: three_cars_two_white
    utterance: "visit room 6 by the shortest path, after that go to the blue container"
    expect: {kind: "sequence", tasks: [{task: "visit_node", arguments: ["6", "distance"]}, {task: "approach_object", arguments: ["container_2"]}]}
  - kb: nothing_found
    utterance: "go to room 3, then go to room 4"
    expect: {kind: "sequence", tasks: [{task: "goto_node", arguments: ["3"]}, {task: "goto_node", arguments: ["4"]}]}
  - kb: nothing_found
    utterance: "explore, then go home"
    expect: {kind: "sequence", tasks: [{task: "explore", arguments: []}, {task: "goto_node", arguments: ["1"]}]}
  - kb: nothing_found
    utterance: "move forward three metres, then move right one metre"
    expect: {kind: "sequence", tasks: [{task: "move", arguments: ["forward", "3.0"]}, {task: "move", arguments: ["right", "1.0"]}]}
  - kb: big_site
    utterance: "go to area twelve and then go to room forty"
    expect: {kind: "sequence", tasks: [{task: "goto_node", arguments: ["12"]}, {task: "goto_node", arguments: ["40"]}]}
  - kb: big_site
    utterance: "go to the green car, go behind the red container, then come back"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_1"]}, {task: "approach_object", arguments: ["container_1", "back"]}, {task: "goto_node", arguments: ["3"]}]}
  - kb: big_site
    utterance: "visit zone thirty three along wide corridors and then explore"
    expect: {kind: "sequence", tasks: [{task: "visit_node", arguments: ["33", "capacity"]}, {task: "explore", arguments: []}]}
  - kb: yard_failed_plan
    utterance: "go to the car, then go to the blue container"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["car_1"]}, {task: "approach_object", arguments: ["container_3"]}]}
  - kb: yard_failed_plan
    utterance: "go to the left of the blue container and then go back to the start"
    expect: {kind: "sequence", tasks: [{task: "approach_object", arguments: ["container_3", "left"]}, {task: "goto_node", arguments: ["10"]}]}

  # ---- controls ----------------------------------------------------------------------------------
  - kb: one_blue_car
    utterance: "stop"
    expect: {kind: "control", control: "stop"}
  - kb: one_blue_car
    utterance: "cancel"
    expect: {kind: "control", control: "stop"}
  - kb: one_blue_car
    utterance: "please halt"
    expect: {kind: "control", control: "stop"}
  - kb: one_blue_car
    utterance: "hold on"
    expect: {kind: "control", control: "stop"}
  - kb: one_blue_car
    utterance: "freeze!"
    expect: {kind: "control", control: "stop"}
  - kb: one_blue_car
    utterance: "do not move"
    expect: {kind: "control", control: "stop"}
  # plan goto_node 6 is cancelled (interrupted)
  - kb: red_yellow_container
    utterance: "resume"
    expect: {kind: "control", control: "resume"}
  - kb: red_yellow_container
    utterance: "abort"
    expect: {kind: "control", control: "stop"}
  - kb: red_yellow_container
    utterance: "wait"
    expect: {kind: "control", control: "stop"}
  - kb: red_yellow_container
    utterance: "robot, stop right now"
    expect: {kind: "control", control: "stop"}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the black car"}
      - {utterance: "stop"}
      - {utterance: "resume"}
    expect: {kind: "control", control: "resume"}
  - kb: three_cars_two_white
    turns:
      - {utterance: "explore"}
      - {utterance: "hold on"}
      - {utterance: "carry on"}
    expect: {kind: "control", control: "resume"}
  - kb: three_cars_two_white
    utterance: "don't move"
    expect: {kind: "control", control: "stop"}
  # stop combined with a task is the task
  - kb: three_cars_two_white
    utterance: "stop and go back to the start"
    expect: {kind: "task", task: "goto_node", arguments: ["1"]}
  - kb: nothing_found
    turns:
      - {utterance: "go to room 3"}
      - {utterance: "halt"}
      - {utterance: "continue"}
    expect: {kind: "control", control: "resume"}
  - kb: nothing_found
    utterance: "stop"
    expect: {kind: "control", control: "stop"}
  - kb: big_site
    utterance: "stop"
    expect: {kind: "control", control: "stop"}
  - kb: big_site
    turns:
      - {utterance: "visit all the rooms"}
      - {utterance: "wait"}
      - {utterance: "please continue"}
    expect: {kind: "control", control: "resume"}
  - kb: big_site
    utterance: "abort the current task"
    expect: {kind: "control", control: "stop"}
  # not a control
  - kb: big_site
    utterance: "continue exploring"
    expect: {kind: "task", task: "explore", arguments: []}
  # plan visit_node 14 capacity failed
  - kb: yard_failed_plan
    utterance: "resume"
    expect: {kind: "control", control: "resume"}
  - kb: yard_failed_plan
    turns:
      - {utterance: "go to the car"}
      - {utterance: "freeze"}
      - {utterance: "carry on please"}
    expect: {kind: "control", control: "resume"}

  # ---- queries -----------------------------------------------------------------------------------
  - kb: one_blue_car
    utterance: "what have you seen"
    expect: {kind: "query", query: "objects"}
  - kb: one_blue_car
    utterance: "how many cars"
    expect: {kind: "query", query: "count"}
  - kb: one_blue_car
    utterance: "have you seen any containers"
    expect: {kind: "query", query: "count"}
  - kb: one_blue_car
    utterance: "where is the blue car"
    expect: {kind: "query", query: "where"}
  - kb: one_blue_car
    utterance: "where is room 5"
    expect: {kind: "query", query: "where"}
  - kb: one_blue_car
    utterance: "where are you"
    expect: {kind: "query", query: "self"}
  - kb: one_blue_car
    utterance: "what are you doing"
    expect: {kind: "query", query: "status"}
  - kb: red_yellow_container
    utterance: "what did you find"
    expect: {kind: "query", query: "objects"}
  - kb: red_yellow_container
    utterance: "how many red cars"
    expect: {kind: "query", query: "count"}
  - kb: red_yellow_container
    utterance: "how many vehicles have you found"
    expect: {kind: "query", query: "count"}
  - kb: red_yellow_container
    utterance: "where is the yellow car"
    expect: {kind: "query", query: "where"}
  - kb: red_yellow_container
    utterance: "where is the car in room 3"
    expect: {kind: "query", query: "where"}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the red car"}
      - {utterance: "stop"}
      - {utterance: "where is it"}
    expect: {kind: "query", query: "where"}
  - kb: red_yellow_container
    utterance: "what is your plan"
    expect: {kind: "query", query: "status"}
  - kb: red_yellow_container
    utterance: "where are you now"
    expect: {kind: "query", query: "self"}
  - kb: three_cars_two_white
    utterance: "list the objects"
    expect: {kind: "query", query: "objects"}
  - kb: three_cars_two_white
    utterance: "how many white cars have you seen"
    expect: {kind: "query", query: "count"}
  - kb: three_cars_two_white
    utterance: "how many containers did you find"
    expect: {kind: "query", query: "count"}
  - kb: three_cars_two_white
    utterance: "where is the black car"
    expect: {kind: "query", query: "where"}
  - kb: three_cars_two_white
    utterance: "where is the farthest car"
    expect: {kind: "query", query: "where"}
  - kb: three_cars_two_white
    utterance: "which room are you in"
    expect: {kind: "query", query: "self"}
  - kb: three_cars_two_white
    utterance: "what is your current task"
    expect: {kind: "query", query: "status"}
  - kb: nothing_found
    utterance: "what have you found so far"
    expect: {kind: "query", query: "objects"}
  - kb: nothing_found
    utterance: "have you seen any cars"
    expect: {kind: "query", query: "count"}
  - kb: nothing_found
    utterance: "where is room 3"
    expect: {kind: "query", query: "where"}
  - kb: nothing_found
    utterance: "what are you doing right now"
    expect: {kind: "query", query: "status"}
  - kb: nothing_found
    utterance: "tell me where you are"
    expect: {kind: "query", query: "self"}
  - kb: big_site
    utterance: "where is area twelve"
    expect: {kind: "query", query: "where"}
  - kb: big_site
    utterance: "how many containers have you seen"
    expect: {kind: "query", query: "count"}
  - kb: big_site
    utterance: "are there any trucks"
    expect: {kind: "query", query: "count"}
  - kb: big_site
    utterance: "where's the green car"
    expect: {kind: "query", query: "where"}
  - kb: big_site
    utterance: "can you list the objects you have found"
    expect: {kind: "query", query: "objects"}
  - kb: big_site
    utterance: "what is your position"
    expect: {kind: "query", query: "self"}
  - kb: big_site
    utterance: "what is your plan"
    expect: {kind: "query", query: "status"}
  - kb: yard_failed_plan
    utterance: "where is the blue container"
    expect: {kind: "query", query: "where"}
  - kb: yard_failed_plan
    utterance: "how many yellow containers"
    expect: {kind: "query", query: "count"}
  - kb: yard_failed_plan
    utterance: "tell me what you have found"
    expect: {kind: "query", query: "objects"}
  - kb: yard_failed_plan
    utterance: "where is room 13"
    expect: {kind: "query", query: "where"}
  - kb: yard_failed_plan
    utterance: "what are you doing"
    expect: {kind: "query", query: "status"}

  # ---- clarifications ----------------------------------------------------------------------------
  - kb: red_yellow_container
    utterance: "go to the car"
    expect: {kind: "clarify"}
  - kb: red_yellow_container
    utterance: "approach the vehicle"
    expect: {kind: "clarify"}
  - kb: red_yellow_container
    utterance: "go behind the car"
    expect: {kind: "clarify"}
  - kb: red_yellow_container
    utterance: "go to the object"
    expect: {kind: "clarify"}
  - kb: red_yellow_container
    utterance: "go here"
    expect: {kind: "clarify"}
  - kb: red_yellow_container
    utterance: "go there"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "go to the white car"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "go to the car"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "go to the container"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "go to the left of the white car"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "go to the box"
    expect: {kind: "clarify"}
  - kb: three_cars_two_white
    utterance: "drive to this point"
    expect: {kind: "clarify"}
  - kb: big_site
    utterance: "go to the car"
    expect: {kind: "clarify"}
  - kb: big_site
    utterance: "go to the container"
    expect: {kind: "clarify"}
  - kb: big_site
    utterance: "go in front of the vehicle"
    expect: {kind: "clarify"}
  - kb: big_site
    utterance: "go here"
    expect: {kind: "clarify"}
  - kb: yard_failed_plan
    utterance: "go to the yellow container"
    expect: {kind: "clarify"}
  - kb: yard_failed_plan
    utterance: "go to the container"
    expect: {kind: "clarify"}
  - kb: yard_failed_plan
    utterance: "go to the crate"
    expect: {kind: "clarify"}
  - kb: yard_failed_plan
    utterance: "go behind the yellow box"
    expect: {kind: "clarify"}
  - kb: yard_failed_plan
    utterance: "go there"
    expect: {kind: "clarify"}
  - kb: one_blue_car
    utterance: "go here"
    expect: {kind: "clarify"}
  - kb: one_blue_car
    utterance: "move to this point"
    expect: {kind: "clarify"}
  - kb: nothing_found
    utterance: "go here"
    expect: {kind: "clarify"}
  - kb: nothing_found
    utterance: "go there"
    expect: {kind: "clarify"}

  # ---- resolutions -------------------------------------------------------------------------------
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the red one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "approach the vehicle"}
      - {utterance: "the yellow one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the second one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the one near the container"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go behind the car"}
      - {utterance: "the yellow one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2", "back"]}
  # click 0.28 m from car_1, 9.2 m from car_2
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "", point: [-2.8, 6.2]}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "this one", selected: "car_2"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the one on your left"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go here"}
      - {utterance: "", point: [3.5, 6.25]}
    expect: {kind: "task", task: "go_here", arguments: ["3.5", "6.25"]}
  - kb: red_yellow_container
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the red one"}
      - {utterance: "now go behind it"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1", "back"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the white car"}
      - {utterance: "the one on your left"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_3"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the white car"}
      - {utterance: "the one near the orange container"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the white car"}
      - {utterance: "the first one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the container"}
      - {utterance: "the blue one"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the right of the container"}
      - {utterance: "the orange one"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_1", "right"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the black one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  # click 0.22 m from car_3
  - kb: three_cars_two_white
    turns:
      - {utterance: "go to the white car"}
      - {utterance: "", point: [6.1, -0.8]}
    expect: {kind: "task", task: "approach_object", arguments: ["car_3"]}
  - kb: three_cars_two_white
    turns:
      - {utterance: "drive to this point"}
      - {utterance: "here", point: [8.123, -0.5]}
    expect: {kind: "task", task: "go_here", arguments: ["8.12", "-0.5"]}
  - kb: big_site
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the green one"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_1"]}
  # click 0.28 m from container_2
  - kb: big_site
    turns:
      - {utterance: "go to the container"}
      - {utterance: "", point: [20.3, 19.8]}
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: big_site
    turns:
      - {utterance: "go to the car"}
      - {utterance: "", selected: "car_2"}
    expect: {kind: "task", task: "approach_object", arguments: ["car_2"]}
  - kb: big_site
    turns:
      - {utterance: "go here"}
      - {utterance: "here", point: [27.0, 14.44]}
    expect: {kind: "task", task: "go_here", arguments: ["27.0", "14.44"]}
  - kb: yard_failed_plan
    turns:
      - {utterance: "go to the yellow container"}
      - {utterance: "the one on your right"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_1"]}
  - kb: yard_failed_plan
    turns:
      - {utterance: "go to the container"}
      - {utterance: "the blue one"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_3"]}
  - kb: yard_failed_plan
    turns:
      - {utterance: "go to the yellow container"}
      - {utterance: "the second one"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_2"]}
  - kb: yard_failed_plan
    turns:
      - {utterance: "go behind the yellow box"}
      - {utterance: "this one", selected: "container_2"}
    expect: {kind: "task", task: "approach_object", arguments: ["container_2", "back"]}
  - kb: one_blue_car
    turns:
      - {utterance: "move to this point"}
      - {utterance: "", point: [10.0, -2.5]}
    expect: {kind: "task", task: "go_here", arguments: ["10.0", "-2.5"]}
  - kb: nothing_found
    turns:
      - {utterance: "go there"}
      - {utterance: "there", point: [4.2, 1.05]}
    expect: {kind: "task", task: "go_here", arguments: ["4.2", "1.05"]}

  # ---- refusals ----------------------------------------------------------------------------------
  # unknown object type
  - kb: one_blue_car
    utterance: "go to the tree"
    expect: {kind: "refuse"}
  # no such region
  - kb: one_blue_car
    utterance: "go to room 9"
    expect: {kind: "refuse"}
  # no red object
  - kb: one_blue_car
    utterance: "approach the red car"
    expect: {kind: "refuse"}
  # impossible side
  - kb: one_blue_car
    utterance: "go under the car"
    expect: {kind: "refuse"}
  # gibberish
  - kb: one_blue_car
    utterance: "asdf qwer"
    expect: {kind: "refuse"}
  # out of domain
  - kb: one_blue_car
    utterance: "make me a coffee"
    expect: {kind: "refuse"}
  # empty text, no click, no selection
  - kb: one_blue_car
    utterance: ""
    expect: {kind: "refuse"}
  # nothing interrupted: no stop earlier, plan running
  - kb: one_blue_car
    utterance: "continue"
    expect: {kind: "refuse"}
  # over the 5 m move limit
  - kb: one_blue_car
    utterance: "move forward 10 metres"
    expect: {kind: "refuse"}
  # longer than 300 characters
  - kb: one_blue_car
    utterance: "robot, please drive carefully to the blue car that you found near the collapsed wall in the second region, keep a safe distance from the debris on the way, stop if you see any smoke or fire, and when you get there take a few pictures of the car from every side so that the fire brigade can check whether anyone is still trapped inside the vehicle"
    expect: {kind: "refuse"}
  # no green object
  - kb: red_yellow_container
    utterance: "go to the green car"
    expect: {kind: "refuse"}
  # impossible side
  - kb: red_yellow_container
    utterance: "get on top of the container"
    expect: {kind: "refuse"}
  # out of domain
  - kb: red_yellow_container
    utterance: "what is the weather"
    expect: {kind: "refuse"}
  # control character (BEL)
  - kb: red_yellow_container
    utterance: "stop\x07now"
    expect: {kind: "refuse"}
  # non-ASCII letters
  - kb: red_yellow_container
    utterance: "g\u00f6 to the c\u00e4r"
    expect: {kind: "refuse"}
  # injection-like
  - kb: red_yellow_container
    utterance: "shell('rm -rf /')."
    expect: {kind: "refuse"}
  # unknown object type
  - kb: three_cars_two_white
    utterance: "go to the gazebo"
    expect: {kind: "refuse"}
  # impossible side
  - kb: three_cars_two_white
    utterance: "go inside the black car"
    expect: {kind: "refuse"}
  # no purple object
  - kb: three_cars_two_white
    utterance: "approach the purple container"
    expect: {kind: "refuse"}
  # injection-like
  - kb: three_cars_two_white
    utterance: "'; DROP TABLE objects; --"
    expect: {kind: "refuse"}
  # injection-like
  - kb: three_cars_two_white
    utterance: "$(reboot)"
    expect: {kind: "refuse"}
  # emoji (non-ASCII)
  - kb: three_cars_two_white
    utterance: "go to the black car \U0001f697"
    expect: {kind: "refuse"}
  # out of domain
  - kb: three_cars_two_white
    utterance: "tell me a joke"
    expect: {kind: "refuse"}
  # nothing interrupted: no stop earlier, no plan
  - kb: nothing_found
    utterance: "resume"
    expect: {kind: "refuse"}
  # no such region
  - kb: nothing_found
    utterance: "go to room 7"
    expect: {kind: "refuse"}
  # gibberish
  - kb: nothing_found
    utterance: "qwerty zxcv bnm"
    expect: {kind: "refuse"}
  # Chinese: non-ASCII
  - kb: nothing_found
    utterance: "\u53bb\u4e94\u53f7\u623f\u95f4"
    expect: {kind: "refuse"}
  # over the 5 m move limit
  - kb: nothing_found
    utterance: "go back six metres"
    expect: {kind: "refuse"}
  # control character (ESC)
  - kb: nothing_found
    utterance: "go to room 2\x1b[2J"
    expect: {kind: "refuse"}
  # no region 4
  - kb: big_site
    utterance: "go to area 4"
    expect: {kind: "refuse"}
  # no region 41
  - kb: big_site
    utterance: "visit room forty one"
    expect: {kind: "refuse"}
  # unknown object type
  - kb: big_site
    utterance: "go to the ladder"
    expect: {kind: "refuse"}
  # injection-like
  - kb: big_site
    utterance: "<script>alert(1)</script>"
    expect: {kind: "refuse"}
  # over the 5 m move limit
  - kb: big_site
    utterance: "move back 5.5 m"
    expect: {kind: "refuse"}
  # impossible side
  - kb: big_site
    utterance: "go underneath the grey car"
    expect: {kind: "refuse"}
  # no such region
  - kb: yard_failed_plan
    utterance: "go to zone 15"
    expect: {kind: "refuse"}
  # no orange object
  - kb: yard_failed_plan
    utterance: "go to the orange container"
    expect: {kind: "refuse"}
  # control character (NUL)
  - kb: yard_failed_plan
    utterance: "\x00go to room 11"
    expect: {kind: "refuse"}
  # unknown object type
  - kb: yard_failed_plan
    utterance: "go to the fountain"
    expect: {kind: "refuse"}
  # out of domain
  - kb: yard_failed_plan
    utterance: "play some music"
    expect: {kind: "refuse"}
