# Held-out evaluation set for the nifti_dialogue interpreter (written without reading the interpreter).
#
# Each case: kb (a name under `kbs`), utterance (+ optional point [x, y] in the map frame and selected object id),
# or `turns` (a conversation; only the LAST turn's result is checked), and `expect`:
#   kind: task | sequence | control | query | clarify | refuse
#   task + arguments (kind task), tasks: [{task, arguments}] (kind sequence), control: stop | resume,
#   query: objects | count | where | self | status.  For clarify and refuse only `kind` is checked.
# Conventions: "to" an object is approach_object [id] (nearest side), a side is approach_object [id, side];
# "go back" / "go home" / "return to the start" is goto_node [start_region]; a click / "here" is go_here [x, y];
# "a bit" / "a little" is 1.0 m; numbers are printed as Python prints a float ("2.0", "12.5").
# Left/right of the robot follow REP 103 (x ahead along the yaw, y to the left).
#
# Geometry worked out per KB (robot-frame (ahead, left) of each object):
#   one_car:    yaw 0,      car_1 (6.0, 1.0)
#   two_cars:   yaw 0,      car_1 (2.0, 5.0) left, car_2 (1.0, -3.0) right and closest, container_1 next to car_1
#   same_color: yaw pi/2 (facing north, left = west): car_1 (2.0, -5.0) right, car_2 (2.0, 5.0) left,
#               container_1 (-6.0, -0.5) behind
#   big:        yaw pi (facing west, left = south): car_1 (-10, -2) behind, car_2 (2, 8) left and closest,
#               car_3 (-3, -12) right and farthest, container_1 (3, 7) left and next to car_2,
#               container_2 (-15, -15) behind-right
kbs:
  one_car:
    robot: {x: 0.0, y: 0.0, yaw: 0.0, region: 1}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 20.0}
      - {id: 2, x: 5.0, y: 0.0, area: 15.0}
      - {id: 3, x: 6.0, y: 4.0, area: 10.0}
      - {id: 4, x: 10.0, y: 0.0, area: 12.0}
    objects:
      - {id: car_1, type: car, color: red, x: 6.0, y: 1.0, yaw: 0.0, region: 2}
    plan: {task: "", state: ""}

  two_cars:
    robot: {x: 2.0, y: 0.0, yaw: 0.0, region: 2}
    start_region: 1
    regions:
      - {id: 1, x: -2.0, y: 0.0, area: 18.0}
      - {id: 2, x: 2.0, y: 0.0, area: 14.0}
      - {id: 3, x: 4.0, y: 5.0, area: 9.5}
      - {id: 4, x: 3.0, y: -3.0, area: 11.0}
      - {id: 5, x: 8.0, y: 0.0, area: 20.0}
      - {id: 6, x: 8.0, y: 6.0, area: 7.5}
    objects:
      - {id: car_1, type: car, color: red, x: 4.0, y: 5.0, yaw: 0.0, region: 3}
      - {id: car_2, type: car, color: blue, x: 3.0, y: -3.0, yaw: 1.57, region: 4}
      - {id: container_1, type: container, color: green, x: 5.0, y: 6.0, yaw: 0.0, region: 3}
    plan: {task: explore, arguments: [], state: running}

  same_color:
    robot: {x: 0.0, y: 0.0, yaw: 1.5707963267948966, region: 1}
    start_region: 2
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 16.0}
      - {id: 2, x: 0.0, y: -6.0, area: 25.0}
      - {id: 3, x: 5.0, y: 2.0, area: 12.0}
      - {id: 4, x: -5.0, y: 2.0, area: 12.0}
      - {id: 5, x: 0.0, y: 8.0, area: 30.0}
    objects:
      - {id: car_1, type: car, color: white, x: 5.0, y: 2.0, yaw: 0.0, region: 3}
      - {id: car_2, type: car, color: white, x: -5.0, y: 2.0, yaw: 3.14, region: 4}
      - {id: container_1, type: container, color: grey, x: 0.5, y: -6.0, yaw: 0.0, region: 2}
    plan: {task: goto_node, arguments: ["1"], state: done}

  empty:
    robot: {x: 1.0, y: 1.0, yaw: -1.5707963267948966, region: 2}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 10.0}
      - {id: 2, x: 1.0, y: 1.5, area: 8.0}
      - {id: 3, x: 0.0, y: 5.0, area: 14.0}
    objects: []
    plan: {task: explore, arguments: [], state: running}

  big:
    robot: {x: 10.0, y: 10.0, yaw: 3.141592653589793, region: 7}
    start_region: 1
    regions:
      - {id: 1, x: 0.0, y: 0.0, area: 30.0}
      - {id: 2, x: 5.0, y: 0.0, area: 12.0}
      - {id: 3, x: 8.0, y: 3.0, area: 10.0}
      - {id: 4, x: 0.0, y: 10.0, area: 22.0}
      - {id: 5, x: 5.0, y: 10.0, area: 9.0}
      - {id: 6, x: 0.0, y: 20.0, area: 18.0}
      - {id: 7, x: 10.0, y: 10.0, area: 14.0}
      - {id: 8, x: 5.0, y: 20.0, area: 11.0}
      - {id: 10, x: 15.0, y: 5.0, area: 16.0}
      - {id: 12, x: 20.0, y: 12.0, area: 20.0}
      - {id: 14, x: 20.0, y: 0.0, area: 13.0}
      - {id: 15, x: 13.0, y: 20.0, area: 17.0}
      - {id: 18, x: 25.0, y: 15.0, area: 8.5}
      - {id: 20, x: 20.0, y: 25.0, area: 24.0}
      - {id: 25, x: 25.0, y: 25.0, area: 12.0}
    objects:
      - {id: car_1, type: car, color: red, x: 20.0, y: 12.0, yaw: 0.0, region: 12}
      - {id: car_2, type: car, color: blue, x: 8.0, y: 2.0, yaw: 1.0, region: 3}
      - {id: car_3, type: car, color: red, x: 13.0, y: 22.0, yaw: -0.5, region: 15}
      - {id: container_1, type: container, color: yellow, x: 7.0, y: 3.0, yaw: 0.0, region: 3}
      - {id: container_2, type: container, color: orange, x: 25.0, y: 25.0, yaw: 0.0, region: 25}
    plan: {task: visit_graph, arguments: [], state: cancelled}

cases:

  # ------------------------------------------------------------------ tasks: objects, sides, synonyms
  - kb: one_car
    utterance: "go to the car"
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: one_car
    utterance: "Please drive to the red vehicle."
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: one_car
    utterance: "go behind the car"
    expect: {kind: task, task: approach_object, arguments: ["car_1", "back"]}
  - kb: one_car
    utterance: "approach the automobile from the left"
    expect: {kind: task, task: approach_object, arguments: ["car_1", "left"]}
  - kb: one_car
    utterance: "head over to the right side of the car"
    expect: {kind: task, task: approach_object, arguments: ["car_1", "right"]}
  - kb: one_car
    utterance: "go to the car \U0001F697"
    # relabelled from task: the issue has non-ASCII input refused with a reason
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "go to the blue car"
    expect: {kind: task, task: approach_object, arguments: ["car_2"]}
  - kb: two_cars
    utterance: "go to the\tred car"
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: two_cars
    utterance: "approach the box from the front"
    expect: {kind: task, task: approach_object, arguments: ["container_1", "front"]}

  # ------------------------------------------------------------------ tasks: ordinals and relations
  - kb: big
    utterance: "go to the last car"
    expect: {kind: task, task: approach_object, arguments: ["car_3"]}
  - kb: big
    utterance: "go to the left side of the second car"
    expect: {kind: task, task: approach_object, arguments: ["car_2", "left"]}
  - kb: two_cars
    utterance: "go to the car near the container"
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: two_cars
    utterance: "drive to the closest car"
    expect: {kind: task, task: approach_object, arguments: ["car_2"]}
  - kb: two_cars
    utterance: "go to the car on your left"
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: same_color
    utterance: "go to the car on your left"
    expect: {kind: task, task: approach_object, arguments: ["car_2"]}
  - kb: same_color
    utterance: "get behind the car on your right"
    expect: {kind: task, task: approach_object, arguments: ["car_1", "back"]}
  - kb: same_color
    utterance: "go to the container behind you"
    expect: {kind: task, task: approach_object, arguments: ["container_1"]}
  - kb: big
    utterance: "approach the container on your left from the front"
    expect: {kind: task, task: approach_object, arguments: ["container_1", "front"]}

  # ------------------------------------------------------------------ tasks: the selected object
  - kb: two_cars
    utterance: "go to the selected object"
    selected: container_1
    expect: {kind: task, task: approach_object, arguments: ["container_1"]}
  - kb: big
    utterance: "go behind the selected car"
    selected: car_3
    expect: {kind: task, task: approach_object, arguments: ["car_3", "back"]}

  # ------------------------------------------------------------------ tasks: regions, start, graph, explore
  - kb: one_car
    utterance: "Could you please navigate to region four, thanks"
    expect: {kind: task, task: goto_node, arguments: ["4"]}
  - kb: big
    utterance: "go to area twelve"
    expect: {kind: task, task: goto_node, arguments: ["12"]}
  - kb: big
    utterance: "drive to room 20"
    expect: {kind: task, task: goto_node, arguments: ["20"]}
  - kb: big
    utterance: "head over to room fifteen"
    expect: {kind: task, task: goto_node, arguments: ["15"]}
  - kb: big
    utterance: "go home"
    expect: {kind: task, task: goto_node, arguments: ["1"]}
  - kb: big
    utterance: "go back"
    expect: {kind: task, task: goto_node, arguments: ["1"]}
  - kb: two_cars
    utterance: "visit room 5"
    expect: {kind: task, task: visit_node, arguments: ["5", "distance"]}
  - kb: two_cars
    utterance: "visit region 3 by the widest passages"
    expect: {kind: task, task: visit_node, arguments: ["3", "capacity"]}
  - kb: same_color
    utterance: "visit area 4 using the safest route"
    expect: {kind: task, task: visit_node, arguments: ["4", "capacity"]}
  - kb: empty
    utterance: "visit all the rooms"
    expect: {kind: task, task: visit_graph, arguments: []}
  - kb: one_car
    utterance: "explore"
    expect: {kind: task, task: explore, arguments: []}

  # ------------------------------------------------------------------ tasks: moves
  - kb: one_car
    utterance: "move forward two metres"
    expect: {kind: task, task: move, arguments: ["forward", "2.0"]}
  - kb: one_car
    utterance: "back up a bit"
    expect: {kind: task, task: move, arguments: ["back", "1.0"]}
  - kb: one_car
    utterance: "move left 1 m"
    expect: {kind: task, task: move, arguments: ["left", "1.0"]}
  - kb: one_car
    utterance: "go right a little"
    expect: {kind: task, task: move, arguments: ["right", "1.0"]}
  - kb: big
    utterance: "move ahead 3.5 metres"
    expect: {kind: task, task: move, arguments: ["forward", "3.5"]}

  # ------------------------------------------------------------------ tasks: clicks
  - kb: one_car
    utterance: "go here"
    point: [12.5, 4.0]
    expect: {kind: task, task: go_here, arguments: ["12.5", "4.0"]}
  - kb: two_cars
    utterance: "drive there"
    point: [6.0, -2.5]
    expect: {kind: task, task: go_here, arguments: ["6.0", "-2.5"]}
  - kb: one_car
    utterance: ""
    point: [-3.5, 7.25]
    expect: {kind: task, task: go_here, arguments: ["-3.5", "7.25"]}

  # ------------------------------------------------------------------ tasks: follow-ups that resolve a clarification
  - kb: two_cars
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the red one"}
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: same_color
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the second one"}
    expect: {kind: task, task: approach_object, arguments: ["car_2"]}
  - kb: same_color
    turns:
      - {utterance: "go to the white car"}
      - {utterance: "the one on your right"}
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: big
    turns:
      - {utterance: "go to the red car"}
      - {utterance: "the first one"}
    expect: {kind: task, task: approach_object, arguments: ["car_1"]}
  - kb: one_car
    turns:
      - {utterance: "go here"}
      - {utterance: "", point: [2.5, -1.5]}
    expect: {kind: task, task: go_here, arguments: ["2.5", "-1.5"]}

  # ------------------------------------------------------------------ tasks: "it" / "that one" = last mentioned
  - kb: one_car
    turns:
      - {utterance: "where is the car?"}
      - {utterance: "go behind it"}
    expect: {kind: task, task: approach_object, arguments: ["car_1", "back"]}
  - kb: two_cars
    turns:
      - {utterance: "where is the blue car?"}
      - {utterance: "go to that one"}
    expect: {kind: task, task: approach_object, arguments: ["car_2"]}
  - kb: big
    turns:
      - {utterance: "where is the orange container"}
      - {utterance: "approach it from the left"}
    expect: {kind: task, task: approach_object, arguments: ["container_2", "left"]}

  # ------------------------------------------------------------------ sequences
  - kb: one_car
    utterance: "go to the car and then come back"
    expect:
      kind: sequence
      tasks:
        - {task: approach_object, arguments: ["car_1"]}
        - {task: goto_node, arguments: ["1"]}
  - kb: one_car
    utterance: "go to room 3 and then go to room 4"
    expect:
      kind: sequence
      tasks:
        - {task: goto_node, arguments: ["3"]}
        - {task: goto_node, arguments: ["4"]}
  - kb: one_car
    utterance: "go behind the car, then move left two metres"
    expect:
      kind: sequence
      tasks:
        - {task: approach_object, arguments: ["car_1", "back"]}
        - {task: move, arguments: ["left", "2.0"]}
  - kb: one_car
    utterance: "go here and then come back"
    point: [4.5, -2.0]
    expect:
      kind: sequence
      tasks:
        - {task: go_here, arguments: ["4.5", "-2.0"]}
        - {task: goto_node, arguments: ["1"]}
  - kb: two_cars
    utterance: "go to the red car and then to the blue car"
    expect:
      kind: sequence
      tasks:
        - {task: approach_object, arguments: ["car_1"]}
        - {task: approach_object, arguments: ["car_2"]}
  - kb: two_cars
    utterance: "visit room 5 and then return to the start"
    expect:
      kind: sequence
      tasks:
        - {task: visit_node, arguments: ["5", "distance"]}
        - {task: goto_node, arguments: ["1"]}
  - kb: big
    utterance: "go to room 12, then go to room 15 and then go to room 20"
    expect:
      kind: sequence
      tasks:
        - {task: goto_node, arguments: ["12"]}
        - {task: goto_node, arguments: ["15"]}
        - {task: goto_node, arguments: ["20"]}
  - kb: big
    utterance: "approach the blue car from the front and then go to the orange container"
    expect:
      kind: sequence
      tasks:
        - {task: approach_object, arguments: ["car_2", "front"]}
        - {task: approach_object, arguments: ["container_2"]}
  - kb: big
    utterance: "navigate to room 25 and then go home"
    expect:
      kind: sequence
      tasks:
        - {task: goto_node, arguments: ["25"]}
        - {task: goto_node, arguments: ["1"]}
  - kb: empty
    utterance: "move forward 1 m and then move right half a metre"
    expect:
      kind: sequence
      tasks:
        - {task: move, arguments: ["forward", "1.0"]}
        - {task: move, arguments: ["right", "0.5"]}

  # ------------------------------------------------------------------ control
  - kb: two_cars
    utterance: "stop"
    expect: {kind: control, control: stop}
  - kb: two_cars
    utterance: "STOP!"
    expect: {kind: control, control: stop}
  - kb: two_cars
    utterance: "cancel the current task"
    expect: {kind: control, control: stop}
  - kb: empty
    utterance: "abort the mission"
    expect: {kind: control, control: stop}
  - kb: empty
    utterance: "halt, please"
    expect: {kind: control, control: stop}
  - kb: two_cars
    utterance: "stop\x07now"
    # relabelled from control stop: the issue has control characters refused with a reason
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "stop \u2014 now!"
    expect: {kind: control, control: stop}
  - kb: big
    utterance: "resume"
    expect: {kind: control, control: resume}
  - kb: big
    utterance: "please continue the interrupted task"
    expect: {kind: control, control: resume}
  - kb: big
    utterance: "carry on with what you were doing"
    expect: {kind: control, control: resume}
  - kb: two_cars
    turns:
      - {utterance: "stop"}
      - {utterance: "resume please"}
    expect: {kind: control, control: resume}

  # ------------------------------------------------------------------ queries
  - kb: two_cars
    utterance: "what have you seen?"
    expect: {kind: query, query: objects}
  - kb: big
    utterance: "what did you find so far"
    expect: {kind: query, query: objects}
  - kb: empty
    utterance: "what have you seen so far?"
    expect: {kind: query, query: objects}
  - kb: big
    utterance: "how many cars have you found?"
    expect: {kind: query, query: count}
  - kb: two_cars
    utterance: "how many boxes are there"
    expect: {kind: query, query: count}
  - kb: empty
    utterance: "how many vehicles"
    expect: {kind: query, query: count}
  - kb: two_cars
    utterance: "where is the red car"
    expect: {kind: query, query: where}
  - kb: big
    utterance: "where's the orange container?"
    expect: {kind: query, query: where}
  - kb: big
    utterance: "where is the second car"
    expect: {kind: query, query: where}
  - kb: two_cars
    turns:
      - {utterance: "go to the blue car"}
      - {utterance: "where is it"}
    expect: {kind: query, query: where}
  - kb: two_cars
    utterance: "where is that one"
    selected: container_1
    expect: {kind: query, query: where}
  - kb: one_car
    utterance: "where are you"
    expect: {kind: query, query: self}
  - kb: big
    utterance: "where are you right now?"
    expect: {kind: query, query: self}
  - kb: two_cars
    utterance: "what are you doing"
    expect: {kind: query, query: status}
  - kb: big
    utterance: "what is your plan"
    expect: {kind: query, query: status}

  # ------------------------------------------------------------------ clarifications
  - kb: same_color
    utterance: "go to the car"
    expect: {kind: clarify}
  - kb: same_color
    utterance: "drive to the white vehicle"
    expect: {kind: clarify}
  - kb: big
    utterance: "go to the red car"
    expect: {kind: clarify}
  - kb: big
    utterance: "go to the container"
    expect: {kind: clarify}
  - kb: two_cars
    utterance: "go to the car"
    expect: {kind: clarify}
  - kb: two_cars
    utterance: "approach the vehicle from behind"
    expect: {kind: clarify}
  - kb: one_car
    utterance: "go here"
    expect: {kind: clarify}
  - kb: two_cars
    utterance: "drive over there"
    expect: {kind: clarify}
  - kb: big
    utterance: "go to this point"
    expect: {kind: clarify}
  - kb: same_color
    turns:
      - {utterance: "go to the car"}
      - {utterance: "the white one"}
    expect: {kind: clarify}

  # ------------------------------------------------------------------ refusals
  - kb: one_car
    utterance: ""
    expect: {kind: refuse}
  - kb: empty
    utterance: "\x00\x01\x02\x1b[2J"
    expect: {kind: refuse}
  - kb: one_car
    utterance: "asdf qwerty zxcv"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "what is the weather like today?"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "make me a coffee"
    expect: {kind: refuse}
  - kb: one_car
    utterance: "go to the tree"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "go to the purple car"
    expect: {kind: refuse}
  - kb: empty
    utterance: "go to the car"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "go to the fourth car"
    expect: {kind: refuse}
  - kb: big
    utterance: "go to room 9"
    expect: {kind: refuse}
  - kb: one_car
    utterance: "go under the car"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "get on top of the box"
    expect: {kind: refuse}
  - kb: big
    utterance: "lorem ipsum dolor sit amet consectetur adipiscing elit sed eiusmod tempor incididunt ut labore et dolore magna aliqua ut enim ad minim veniam quis nostrud exercitation ullamco laboris nisi ut aliquip ex ea commodo consequat lorem ipsum dolor sit amet consectetur adipiscing elit sed eiusmod tempor incididunt ut labore et dolore magna aliqua ut enim ad minim veniam quis nostrud exercitation ullamco laboris nisi ut aliquip ex ea commodo consequat lorem ipsum dolor sit amet consectetur adipiscing elit sed eiusmod tempor incididunt ut labore et dolore magna aliqua ut enim ad minim veniam quis nostr"
    expect: {kind: refuse}
  - kb: big
    utterance: "\u8bf7\u53bb\u7ea2\u8272\u7684\u8f66\u90a3\u91cc"
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "shell('rm -rf /')."
    expect: {kind: refuse}
  - kb: two_cars
    utterance: "'; DROP TABLE objects; --"
    expect: {kind: refuse}
