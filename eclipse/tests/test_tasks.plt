% The task library on the small world of fixtures.pl.
:- begin_tests(tasks).

test(goto_node_one_step, [setup(small_world)]) :-
    plan_of(goto_node(3), [step(goto_node, ['3'], E, L)]), E =:= 0, L > 0.
test(visit_node_distance_takes_shortest, [setup(small_world)]) :-
    plan_of(visit_node(3, distance), Steps), step_nodes(Steps, [2, 3]).
test(visit_node_capacity_avoids_narrow_passage, [setup(small_world)]) :-
    plan_task(visit_node(3, capacity), 0.0, [], plan(Steps, Notes)),
    step_nodes(Steps, [4, 3]), memberchk(bottleneck(B), Notes), B =:= 2.0.
test(visit_node_time_bounds, [setup(small_world)]) :-
    plan_of(visit_node(3, distance), [step(_, _, E1, L1), step(_, _, E2, L2)]),
    par(max_speed, VM), E1 =:= 0, abs(E2 - 5.0 / VM) < 1.0e-9,   % earliest: legs at top speed
    par(speed, V), par(step_s, C), par(slack, K), par(slack_s, KS), par(gap_s, G),
    Max is (5.0 / V + C) * K + KS,
    abs(L1 - (G + Max)) < 1.0e-9, abs(L2 - (2 * (G + Max))) < 1.0e-9.
test(visit_node_here_drives_to_centroid, [setup(small_world)]) :-
    set_robot(0.5, 0.0, 0.0, 1), plan_of(visit_node(1, distance), [step(goto_node, ['1'], _, _)]).
test(unknown_node, [setup(small_world), R == unknown_node(42)]) :- failure_of(visit_node(42, distance), [], R).
test(no_path, [setup(small_world), R == no_path(1, 7)]) :- failure_of(visit_node(7, distance), [], R).
test(bad_criterion, [setup(small_world), R == bad_criterion(shortest)]) :- failure_of(visit_node(3, shortest), [], R).
test(unknown_robot_position, [setup(small_world), R == unknown_robot_position]) :-
    set_robot(none, none, none, none), failure_of(visit_node(3, distance), [], R).
test(min_capacity_blocks_narrow_edges, [setup(small_world)]) :-
    set_param(min_capacity, 1.5), plan_of(visit_node(3, distance), Steps), step_nodes(Steps, [4, 3]).
test(blocked_passage_replans, [setup(small_world)]) :-
    remove_edges([3-4]), plan_of(visit_node(3, capacity), Steps), step_nodes(Steps, [2, 3]).

test(approach_back, [setup(small_world)]) :-
    plan_of(approach_object(car_1, back), Steps),
    step_nodes(Steps, [2, 3, 5]), last(Steps, step(detect, [car_1], _, _)).
test(approach_nearest, [setup(small_world)]) :-
    set_robot(7.0, 3.0, 0.0, none),           % nearest node 6 itself: front
    plan_task(approach_object(car_1, nearest), 0.0, [], plan(Steps, Notes)),
    memberchk(approach_node(6, front), Notes), step_nodes(Steps, [6]).
test(approach_nearest_from_start, [setup(small_world)]) :-
    plan_task(approach_object(car_1, nearest), 0.0, [], plan(_, Notes)),
    memberchk(approach_node(5, back), Notes).   % 11.5 m against 12 m to the front
test(unknown_object, [setup(small_world), R == unknown_object(car_9)]) :- failure_of(approach_object(car_9, back), [], R).
test(no_approach_node, [setup(small_world), R == no_approach_node(car_1, left)]) :- failure_of(approach_object(car_1, left), [], R).
test(bad_side, [setup(small_world), R == bad_side(under)]) :- failure_of(approach_object(car_1, under), [], R).
test(object_without_approach_nodes, [setup(small_world), R == no_approach_node(box_2, nearest)]) :-
    failure_of(approach_object(box_2, nearest), [], R).

test(go_here, [setup(small_world)]) :-
    plan_of(go_here(3.0, 4.0), [step(goto_pose, ['3.0', '4.0'], 0, L)]),
    par(detour, F), par(speed, V), par(step_s, C), par(slack, K), par(slack_s, KS), par(gap_s, G),
    abs(L - (G + (5.0 * F / V + C) * K + KS)) < 1.0e-9.
test(go_here_outside_map, [setup(small_world), R == outside_map(100.0, 0.0)]) :- failure_of(go_here(100.0, 0.0), [], R).

test(move_left_turns, [setup(small_world)]) :-
    plan_of(move(left, 1.0), [step(move, [left, '1.0'], _, L1)]),
    plan_of(move(forward, 1.0), [step(move, [forward, '1.0'], _, L2)]), L1 > L2.
test(move_bad_direction, [setup(small_world), R == bad_direction(up)]) :- failure_of(move(up, 1.0), [], R).
test(move_too_far, [setup(small_world), R == bad_distance(50.0)]) :- failure_of(move(forward, 50.0), [], R).

test(visit_graph_all_reachable_regions, [setup(small_world)]) :-
    plan_task(visit_graph, 0.0, [], plan(Steps, Notes)),
    step_nodes(Steps, Ns), sort(Ns, Set),
    subtract([2, 3, 4], Set, []), memberchk(unreachable([7]), Notes).
test(visit_graph_no_regions, [setup(small_world), R == no_regions]) :-
    replace_graph([node(1, approach, 0.0, 0.0, 0.0, 0.0, car_1, back)], []), failure_of(visit_graph, [], R).
test(tour_two_opt_improves_nearest_neighbour, [setup(small_world)]) :-
    % nodes on a line at x = 0, 3, 4 (start), 5.5, 10: nearest neighbour goes 3, 5.5, 10, 0 (18 m);
    % the best open tour is 3, 0, 5.5, 10 (14 m)
    findall(node(I, region, X, 0.0, 1.0, 0.5, none, none), ( member(I-X, [1-0.0, 2-3.0, 3-4.0, 4-5.5, 5-10.0]) ), Ns),
    replace_graph(Ns, [edge(1, 2, 3.0, 1.0), edge(2, 3, 1.0, 1.0), edge(3, 4, 1.5, 1.0), edge(4, 5, 4.5, 1.0)]),
    tour(3, [1, 2, 4, 5], _, L, [], _),
    L =:= 14.0.
test(nearest_neighbour_alone_is_worse, [setup(small_world)]) :-
    findall(node(I, region, X, 0.0, 1.0, 0.5, none, none), ( member(I-X, [1-0.0, 2-3.0, 3-4.0, 4-5.5, 5-10.0]) ), Ns),
    replace_graph(Ns, [edge(1, 2, 3.0, 1.0), edge(2, 3, 1.0, 1.0), edge(3, 4, 1.5, 1.0), edge(4, 5, 4.5, 1.0)]),
    set_param(two_opt_rounds, 0), tour(3, [1, 2, 4, 5], _, L, [], _), L =:= 18.0.

test(explore_starts_toposeg, [setup(small_world)]) :-
    plan_of(explore, [step(start_toposeg, [], 0, _), step(explore, [], _, inf)]).
test(explore_with_toposeg_running, [setup(small_world)]) :-
    progress(start_toposeg(0.0), ok), plan_of(explore, [step(explore, [], _, inf)]).
test(busy_navigation_refused, [setup(small_world), R == busy(navigation, goto_node(2))]) :-
    progress(start_goto_node(2, 0.0), ok), failure_of(visit_node(3, distance), [], R).

test(user_constraint_inconsistent, [setup(small_world), R == inconsistent(before(goto_node(3), goto_node(2)))]) :-
    failure_of(visit_node(3, distance), [before(goto_node(3), goto_node(2))], R).
test(user_deadline_inconsistent, [setup(small_world), R == inconsistent(deadline(15))]) :-
    failure_of(visit_node(3, distance), [deadline(15)], R).
test(user_deadline_tightens_bounds, [setup(small_world)]) :-
    plan_task(visit_node(3, distance), 0.0, [deadline(25)], plan([_, step(_, _, _, L)], _)), L =:= 25.
test(user_release_delays_start, [setup(small_world)]) :-
    plan_task(visit_node(3, distance), 0.0, [release(goto_node(3), 30)], plan([_, step(_, _, E, _)], _)), E =:= 30.
test(compatibility_during_with_running_toposeg, [setup(small_world)]) :-
    progress(start_toposeg(0.0), ok),
    plan_task(visit_node(3, distance), 5.0, [during(goto_node(3), toposeg)], plan(_, _)).
test(unknown_activity, [setup(small_world), R == unknown_activity(goto_node(9))]) :-
    failure_of(visit_node(3, distance), [before(goto_node(9), goto_node(3))], R).
test(unknown_constraint, [setup(small_world), R == unknown_constraint(soon(goto_node(3)))]) :-
    failure_of(visit_node(3, distance), [soon(goto_node(3))], R).

test(request_parsing, [setup(small_world)]) :-
    request_task(visit_node, ['12', capacity], visit_node(12, capacity)),
    request_task(go_here, ['12.5', '4.0'], go_here(12.5, 4.0)),
    request_task(approach_object, [car_1], approach_object(car_1, nearest)),
    catch(request_task(goto_node, [abc], _), plan_failure(E1), true), E1 == bad_node_id(abc),
    catch(request_task(fly, [], _), plan_failure(E2), true), E2 == unknown_task(fly),
    catch(request_task(move, [left], _), plan_failure(E3), true), E3 == bad_arguments(move, [left]).

:- end_tests(tasks).
