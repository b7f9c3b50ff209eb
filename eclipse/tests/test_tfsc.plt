% Successor-state axioms, Poss, progression.
:- begin_tests(tfsc).

test(ssa_start_makes_process, [nondet, setup(small_world)]) :-
    process(slam, toposeg, do(start_toposeg(1.0), s0)).
test(ssa_persists_over_other_actions, [nondet, setup(small_world)]) :-
    process(slam, toposeg, do(start_goto_node(2, 2.0), do(start_toposeg(1.0), s0))).
test(ssa_end_stops_process, [setup(small_world), fail]) :-
    process(slam, toposeg, do(end_toposeg(3.0), do(start_toposeg(1.0), s0))).
test(ssa_end_of_other_process_keeps_it, [nondet, setup(small_world)]) :-
    S = do(end_goto_node(2, 4.0), do(start_goto_node(2, 2.0), do(start_toposeg(1.0), s0))),
    process(slam, toposeg, S), \+ process(navigation, _, S).
test(started_time, [nondet, setup(small_world)]) :-
    started(vision, detect(car_1), T, do(start_goto_node(2, 5.0), do(start_detect(car_1, 2.5), s0))),
    T =:= 2.5.
test(idle_initially, [setup(small_world), all(C == [slam, navigation, vision])]) :- idle(C, s0).
test(time_of_situation, [setup(small_world)]) :- time(do(start_toposeg(4.0), s0), T), T =:= 4.0.

test(poss_start_when_idle, [setup(small_world)]) :- poss(start_toposeg(0.0), s0).
test(poss_start_when_busy, [setup(small_world), Why == busy(slam, toposeg)]) :-
    poss_why(start_toposeg(2.0), do(start_toposeg(1.0), s0), Why).
test(poss_start_before_time_of_situation, [setup(small_world), Why == too_early(0.5, 1.0)]) :-
    poss_why(start_goto_node(2, 0.5), do(start_toposeg(1.0), s0), Why).
test(poss_end_needs_process, [setup(small_world), Why == not_running(slam, toposeg)]) :-
    poss_why(end_toposeg(1.0), s0, Why).
test(poss_end_when_running, [setup(small_world)]) :- poss(end_toposeg(2.0), do(start_toposeg(1.0), s0)).
test(poss_goto_unknown_node, [setup(small_world), Why == unknown_node(42)]) :- poss_why(start_goto_node(42, 0.0), s0, Why).
test(poss_goto_unreachable_node, [setup(small_world), Why == no_path(1, 7)]) :- poss_why(start_goto_node(7, 0.0), s0, Why).
test(poss_goto_from_node_reached_in_projection, [setup(small_world)]) :-
    S = do(end_goto_node(3, 10.0), do(start_goto_node(3, 0.0), s0)),
    at_node(3, S), poss(start_goto_node(5, 11.0), S).
test(poss_explore_needs_toposeg, [setup(small_world), Why == requires(slam, toposeg)]) :- poss_why(start_explore(0.0), s0, Why).
test(poss_explore_with_toposeg, [setup(small_world)]) :- poss(start_explore(1.0), do(start_toposeg(0.0), s0)).
test(poss_detect_unknown_object, [setup(small_world), Why == unknown_object(car_9)]) :- poss_why(start_detect(car_9, 0.0), s0, Why).
test(poss_move_bad_direction, [setup(small_world), Why == bad_direction(up)]) :- poss_why(start_move(up, 1.0, 0.0), s0, Why).
test(legal_sequence_stops_at_first_impossible, [setup(small_world), Why == failed(start_goto_node(4, 2.0), busy(navigation, goto_node(2)))]) :-
    legal([start_goto_node(2, 1.0), start_goto_node(4, 2.0)], s0, _, Why).

test(progression_updates_s0, [nondet, setup(small_world)]) :-
    progress(start_toposeg(1.0), ok), progress(start_goto_node(2, 2.0), ok),
    process(slam, toposeg, s0), process(navigation, goto_node(2), s0), time(s0, T), T =:= 2.0,
    progress(end_goto_node(2, 8.0), ok),
    \+ process(navigation, _, s0), running(slam, [toposeg]).
test(progression_refuses_impossible, [setup(small_world), Why == not_running(navigation, goto_node(3))]) :-
    progress(end_goto_node(3, 1.0), Why), time(s0, T), T =:= 0.0.
test(restore_situation, [nondet, setup(small_world)]) :-
    restore_situation(5.0, [run(slam, toposeg, 1.0)]),
    started(slam, toposeg, T0, s0), T0 =:= 1.0, time(s0, T), T =:= 5.0.

test(effects_goto_node_reported, [setup(small_world)]) :-
    effects(goto_node(1), ok), effects(goto_node(3), W), W == not_at_node(3, 1).
test(effects_goto_node_by_pose, [setup(small_world)]) :-
    set_robot(4.0, 3.0, 0.0, none), effects(goto_node(3), ok).   % within the region's radius
test(effects_goto_pose, [setup(small_world)]) :-
    effects(goto_pose(0.5, 0.5), ok), effects(goto_pose(3.0, 0.0), W), W = not_at_pose(3.0, 0.0, _).
test(effects_detect, [setup(small_world)]) :-
    effects(detect(car_1), ok), remove_objects([car_1]), effects(detect(car_1), W), W == object_lost(car_1).

:- end_tests(tfsc).
