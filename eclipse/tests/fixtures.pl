% fixtures.pl: small worlds for the tests.
%
%   4 ---5m--- 3 --1.5m-- 5 (approach, back of car_1)
%   |          |  \
% 5.5m      5m,0.8 2m--- 6 (approach, front of car_1)
%   |          |
%   1 ---5m--- 2            7 (region, not connected)
%
% Capacities 2.0 except 2-3 (0.8 m, narrow); the robot is in node 1 at (0, 0).

small_world :-
    retractall(param(_, _)),
    restore_situation(0.0, []),
    replace_graph([node(1, region, 0.0, 0.0, 20.0, 0.9, none, none),
                   node(2, region, 5.0, 0.0, 20.0, 0.9, none, none),
                   node(3, region, 5.0, 5.0, 20.0, 0.8, none, none),
                   node(4, region, 0.0, 5.0, 20.0, 0.7, none, none),
                   node(5, approach, 6.0, 6.0, 0.0, 0.0, car_1, back),
                   node(6, approach, 7.0, 4.0, 0.0, 0.0, car_1, front),
                   node(7, region, 30.0, 30.0, 10.0, 0.9, none, none)],
                  [edge(1, 2, 5.0, 2.0), edge(2, 3, 5.0, 0.8), edge(3, 4, 5.0, 2.0),
                   edge(4, 1, 5.5, 2.0), edge(3, 5, 1.5, 1.0), edge(3, 6, 2.0, 1.0)]),
    retractall(object(_, _, _, _, _, _)),
    upsert_objects([object(car_1, car, red, 6.5, 5.0, 0.0), object(box_2, container, blue, 30.0, 31.0, 0.0)]),
    set_robot(0.0, 0.0, 0.0, 1).

% plan_of(+Task, -Steps): plan from s0 at time 0 without extra constraints.
plan_of(Task, Steps) :- plan_task(Task, 0.0, [], plan(Steps, _)).

% failure_of(+Task, +Constraints, -Reason)
failure_of(Task, Cs, Reason) :- catch((plan_task(Task, 0.0, Cs, _), Reason = none), plan_failure(Reason), true).

step_nodes(Steps, Ns) :- findall(N, ( member(step(goto_node, [A], _, _), Steps), atom_number(A, N) ), Ns).
step_actions(Steps, As) :- findall(A, member(step(A, _, _, _), Steps), As).
