# Spoken command benchmark (tests/bench/dialogue_asr.py): operator commands over one small site, with the
# kind and task the understanding should give for the typed text. The bench synthesizes every command with
# espeak-ng, recognizes it with the grammar of this knowledge, and compares interpret(recognized text) with
# interpret(command text). `point`: the clicked map point both interpretations get ("go here").
# `out_of_grammar`: speech the grammar does not cover; the recognizer should not accept it.
#
# Site: robot in region 1 facing east; every object has its own colour. The plan goto_node 4 was cancelled,
# so "resume" re-posts it.
knowledge:
  robot: {x: 0.0, y: 0.0, yaw: 0.0, region: 1}
  start_region: 1
  regions:
    - {id: 1, x: 0.0, y: 0.0}
    - {id: 2, x: 9.0, y: 1.0}
    - {id: 3, x: 16.0, y: -3.0}
    - {id: 4, x: 10.0, y: 10.0}
    - {id: 5, x: 3.0, y: 12.0}
    - {id: 6, x: -6.0, y: 8.0}
    - {id: 7, x: 20.0, y: 14.0}
    - {id: 8, x: 24.0, y: 2.0}
  objects:
    - {id: car_1, type: car, color: red, x: 8.0, y: 2.0, region: 2}
    - {id: car_2, type: car, color: blue, x: 15.0, y: -3.0, region: 3}
    - {id: car_3, type: car, color: white, x: 4.0, y: 12.0, region: 5}
    - {id: container_1, type: container, color: green, x: 10.0, y: 10.0, region: 4}
    - {id: container_2, type: container, color: yellow, x: -6.0, y: 8.0, region: 6}
    - {id: container_3, type: container, color: orange, x: 20.0, y: 15.0, region: 7}
  plan: {task: goto_node, arguments: ["4"], state: cancelled}

commands:
  # objects
  - {text: go to the red car, kind: task, task: approach_object}
  - {text: drive to the blue car, kind: task, task: approach_object}
  - {text: approach the white car, kind: task, task: approach_object}
  - {text: approach the green container from the left, kind: task, task: approach_object}
  - {text: go behind the yellow container, kind: task, task: approach_object}
  - {text: go to the front of the red car, kind: task, task: approach_object}
  - {text: please go to the orange container, kind: task, task: approach_object}
  - {text: can you approach the blue car from behind, kind: task, task: approach_object}
  - {text: navigate to the closest car, kind: task, task: approach_object}
  - {text: go to the nearest container, kind: task, task: approach_object}
  - {text: head to the second car, kind: task, task: approach_object}
  - {text: go to the first container, kind: task, task: approach_object}
  - {text: move to the left of the white car, kind: task, task: approach_object}
  - {text: go to the car near the green container, kind: task, task: approach_object}
  - {text: approach the container in region six, kind: task, task: approach_object}
  - {text: go to the right side of the blue car, kind: task, task: approach_object}
  - {text: go to the red car please, kind: task, task: approach_object}
  - {text: drive to the white vehicle, kind: task, task: approach_object}
  - {text: go to the green box, kind: task, task: approach_object}
  # regions
  - {text: go to region three, kind: task, task: goto_node}
  - {text: drive to room five, kind: task, task: goto_node}
  - {text: navigate to area seven, kind: task, task: goto_node}
  - {text: head to region two, kind: task, task: goto_node}
  - {text: go back to region one, kind: task, task: goto_node}
  - {text: go home, kind: task, task: goto_node}
  - {text: return to the start, kind: task, task: goto_node}
  - {text: come back, kind: task, task: goto_node}
  - {text: go back to the starting point, kind: task, task: goto_node}
  - {text: visit region four, kind: task, task: visit_node}
  - {text: visit room eight, kind: task, task: visit_node}
  - {text: visit every region, kind: task, task: visit_graph}
  - {text: visit all the rooms, kind: task, task: visit_graph}
  # exploration
  - {text: explore, kind: task, task: explore}
  - {text: explore the area, kind: task, task: explore}
  - {text: start exploring, kind: task, task: explore}
  - {text: look around, kind: task, task: explore}
  # small moves
  - {text: move forward two metres, kind: task, task: move}
  - {text: go back one metre, kind: task, task: move}
  - {text: back up a little, kind: task, task: move}
  - {text: move left three metres, kind: task, task: move}
  - {text: drive forward a bit, kind: task, task: move}
  - {text: move right one and a half metres, kind: task, task: move}
  - {text: go forward five metres, kind: task, task: move}
  - {text: reverse two metres, kind: task, task: move}
  - {text: turn left, kind: task, task: move}
  - {text: turn right, kind: task, task: move}
  # clicked points
  - {text: go here, kind: task, task: go_here, point: [6.0, 4.0]}
  - {text: go to this point, kind: task, task: go_here, point: [6.0, 4.0]}
  - {text: drive there, kind: task, task: go_here, point: [6.0, 4.0]}
  # controls
  - {text: stop, kind: control, control: stop}
  - {text: stop that, kind: control, control: stop}
  - {text: cancel the task, kind: control, control: stop}
  - {text: halt, kind: control, control: stop}
  - {text: wait, kind: control, control: stop}
  - {text: resume, kind: control, control: resume}
  - {text: continue, kind: control, control: resume}
  - {text: carry on, kind: control, control: resume}
  # questions
  - {text: what have you seen, kind: query}
  - {text: how many cars have you seen, kind: query}
  - {text: how many containers did you find, kind: query}
  - {text: where is the red car, kind: query}
  - {text: where is the green container, kind: query}
  - {text: where are you, kind: query}
  - {text: what are you doing, kind: query}
  - {text: what is your plan, kind: query}
  - {text: where are the containers, kind: query}
  - {text: what did you find, kind: query}
  # two tasks
  - {text: go to the red car and then explore, kind: sequence}
  - {text: go to region two and then come back, kind: sequence}
  - {text: approach the blue car then go home, kind: sequence}
  - {text: explore and then return to the start, kind: sequence}
  # answers to a question back (no question pending here: the understanding asks what to do)
  - {text: the red one, kind: clarify}
  - {text: the second one, kind: clarify}
  - {text: the yellow container, kind: clarify}

out_of_grammar:
  - the weather is nice today
  - i think we should have lunch soon
  - my favourite food is pizza
  - can you hear me at all
  - this is a test of the broadcast system
  - the quick brown fox jumps over the lazy dog
  - where did i leave my keys
  - bring me a cup of coffee
  - how old are you
  - tell me a joke
  - open the window in the kitchen
  - switch off the lights
