% Knowledge updates: validation, replacement, both edge directions.
:- begin_tests(knowledge).

test(edges_both_directions, [setup(small_world)]) :- once(edge(1, 2, D, _)), once(edge(2, 1, D, _)).
test(replace_graph_unknown_end, [setup(small_world), throws(kb_error(unknown_node(9)))]) :-
    replace_graph([node(1, region, 0.0, 0.0, 1.0, 0.5, none, none)], [edge(1, 9, 1.0, 1.0)]).
test(refused_update_keeps_knowledge, [setup(small_world)]) :-
    catch(replace_graph([node(1, region, 0.0, 0.0, 1.0, 0.5, none, none)], [edge(1, 9, 1.0, 1.0)]), _, true),
    aggregate_all(count, node(_, _, _, _, _, _, _, _), 7).
test(replace_graph_duplicate_node, [setup(small_world), throws(kb_error(duplicate_node(1)))]) :-
    replace_graph([node(1, region, 0.0, 0.0, 1.0, 0.5, none, none),
                   node(1, region, 1.0, 0.0, 1.0, 0.5, none, none)], []).
test(replace_graph_duplicate_edge, [setup(small_world), throws(kb_error(duplicate_edge(1-2)))]) :-
    replace_graph([node(1, region, 0.0, 0.0, 1.0, 0.5, none, none),
                   node(2, region, 1.0, 0.0, 1.0, 0.5, none, none)],
                  [edge(1, 2, 1.0, 1.0), edge(2, 1, 1.0, 1.0)]).
test(bad_node_kind, [setup(small_world), throws(kb_error(bad_node(_)))]) :-
    upsert_nodes([node(8, corridor, 0.0, 0.0, 1.0, 0.5, none, none)]).
test(approach_node_needs_side, [setup(small_world), throws(kb_error(bad_node(_)))]) :-
    upsert_nodes([node(8, approach, 0.0, 0.0, 0.0, 0.0, car_1, above)]).
test(replace_graph_replaces, [setup(small_world)]) :-
    replace_graph([node(10, region, 0.0, 0.0, 1.0, 0.5, none, none),
                   node(11, region, 1.0, 0.0, 1.0, 0.5, none, none)], [edge(10, 11, 1.0, 1.0)]),
    \+ node(1, _, _, _, _, _, _, _), \+ edge(1, _, _, _), edge(11, 10, _, _).
test(upsert_and_remove_nodes, [setup(small_world)]) :-
    upsert_nodes([node(8, region, 9.0, 9.0, 4.0, 0.5, none, none)]),
    upsert_edges([edge(8, 7, 3.0, 1.0)]), edge(7, 8, 3.0, 1.0),
    remove_nodes([8]), \+ node(8, _, _, _, _, _, _, _), \+ edge(7, 8, _, _).
test(upsert_edge_replaces, [setup(small_world)]) :-
    upsert_edges([edge(2, 1, 7.0, 0.5)]),
    findall(D, edge(1, 2, D, _), [7.0]).
test(remove_unknown_edge, [setup(small_world), throws(kb_error(unknown_edge(1, 3)))]) :- remove_edges([1-3]).
test(objects_upsert_and_remove, [setup(small_world)]) :-
    upsert_objects([object(car_1, car, green, 1.0, 2.0, 0.5)]),
    object(car_1, car, green, _, _, _), \+ object(car_1, _, red, _, _, _),
    remove_objects([car_1]), \+ object(car_1, _, _, _, _, _).
test(approach_nodes_of_object, [setup(small_world), all(S-N == [back-5, front-6])]) :- approach_node(car_1, S, N).
test(robot_unknown_node, [setup(small_world), throws(kb_error(unknown_node(99)))]) :- set_robot(0.0, 0.0, 0.0, 99).
test(robot_start_node_from_pose, [setup(small_world)]) :-
    set_robot(4.6, 4.2, 0.0, none), robot_start_node(N), N == 3.
test(params, [setup(small_world)]) :-
    set_param(speed, 0.5), par(speed, V), V =:= 0.5,
    catch(set_param(warp, 1.0), kb_error(E), true), E == unknown_param(warp).
test(large_batch, [setup(small_world)]) :-
    numlist(1, 600, Ids),
    findall(node(I, region, X, 0.0, 1.0, 0.5, none, none), ( member(I, Ids), X is I * 1.0 ), Ns),
    findall(edge(I, J, 1.0, 1.0), ( member(I, Ids), I < 600, J is I + 1 ), Es),
    replace_graph(Ns, Es),
    aggregate_all(count, edge(_, _, _, _), 1198).

:- end_tests(knowledge).
