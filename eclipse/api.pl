% api.pl: the predicates the Python bridge calls. Each binds its last argument to ok(Value) or
% fail(ReasonText), ReasonText being an error(...) term as text; none fails or throws, except for
% the interrupts of the query interface (time limit, abort, cancel), which pass through.

guarded(Goal, Value, R) :-
    catch(( once(Goal) -> R = ok(Value) ; R = fail('error(internal_failure)') ), E, caught(E, R)).

caught(kb_error(X), fail(T)) :- !, term_text(error(X), T).
caught(plan_failure(X), fail(T)) :- !, term_text(error(X), T).
caught(error(Formal, _), fail(T)) :- !, term_text(error(exception(Formal)), T).
caught(E, _) :- throw(E).

api_replace_graph(Nodes, Edges, R) :- guarded(replace_graph(Nodes, Edges), done, R).
api_upsert_nodes(Nodes, R) :- guarded(upsert_nodes(Nodes), done, R).
api_remove_nodes(Ids, R) :- guarded(remove_nodes(Ids), done, R).
api_upsert_edges(Edges, R) :- guarded(upsert_edges(Edges), done, R).
api_remove_edges(Pairs, R) :- guarded(remove_edges(Pairs), done, R).
api_upsert_objects(Objects, R) :- guarded(upsert_objects(Objects), done, R).
api_remove_objects(Ids, R) :- guarded(remove_objects(Ids), done, R).
api_set_robot(X, Y, Yaw, Node, R) :- guarded(set_robot(X, Y, Yaw, Node), done, R).
api_set_param(Name, V, R) :- guarded(set_param(Name, V), done, R).

% api_plan(+Task, +Args, +Now, +ConstraintTexts, -R): R = ok(plan(Steps, NoteTexts)) with
% Steps = [[Action, Args, EarliestStart, LatestEnd], ...] (LatestEnd inf when unbounded).
api_plan(Name, Args, Now, CTexts, R) :-
    guarded(api_plan_(Name, Args, Now, CTexts, Steps, Notes), plan(Steps, Notes), R).

api_plan_(Name, Args, Now0, CTexts, Steps, Notes) :-
    request_task(Name, Args, Task),
    now_time(Now0, Now),
    maplist(constraint_term, CTexts, Cs),
    plan_task(Task, Now, Cs, plan(Ss, Ns)),
    findall([A, As, E, L], member(step(A, As, E, L), Ss), Steps),
    maplist(term_text, Ns, Notes).

constraint_term(Text, C) :-
    ( text_term(Text, C0), ground(C0) -> C = C0 ; throw(plan_failure(bad_constraint(Text))) ).

now_time(now, T) :- !, time(s0, T).
now_time(T, T) :- finite(T), !.
now_time(T, _) :- throw(plan_failure(bad_time(T))).

% api_check(+Action, +Args, +Time, -R): R = ok(true) when the action is possible in s0 at Time
% (Action: start_P, end_P, or P for its start), else fail(Reason).
api_check(Name, Args, Time, R) :- guarded(api_check_(Name, Args, Time), true, R).
api_check_(Name, Args, Time0) :-
    now_time(Time0, Time),
    request_action(Name, Args, Time, A),
    poss_why(A, s0, Why),
    ( Why == ok -> true ; throw(plan_failure(Why)) ).

% api_progress(+Action, +Args, +Time, -R): apply start_P/end_P to s0; R = ok(situation(T, Running))
% with Running = [[Component, ProcessText, StartTime], ...].
api_progress(Name, Args, Time, R) :- guarded(api_progress_(Name, Args, Time, S), S, R).
api_progress_(Name, Args, Time0, S) :-
    (   atom_concat(start_, _, Name) -> true
    ;   atom_concat(end_, _, Name) -> true
    ;   throw(plan_failure(not_a_start_or_end_action(Name)))
    ),
    now_time(Time0, Time),
    request_action(Name, Args, Time, A),
    progress(A, Why),
    ( Why == ok -> true ; throw(plan_failure(Why)) ),
    situation_state(S).

situation_state(situation(T, Running)) :-
    time(s0, T),
    findall([C, PT, T0], ( init_running(C, P, T0), term_text(P, PT) ), Running).

% api_effects(+Action, +Args, -R): R = ok(true) when the expected effects of the finished process
% hold in the current knowledge (see effects/2 in tfsc.pl), else fail(Reason).
api_effects(Name, Args, R) :- guarded(api_effects_(Name, Args), true, R).
api_effects_(Name, Args) :-
    (   atom_concat(end_, PName, Name) -> true ; PName = Name ),
    request_action(PName, Args, 0, A),
    (   starts(A, _, P, _) -> true ; throw(plan_failure(unknown_action(Name))) ),
    effects(P, Why),
    ( Why == ok -> true ; throw(plan_failure(Why)) ).

% api_restore(+T, +Running, -R): Running as returned by api_progress.
api_restore(T, Running, R) :- guarded(api_restore_(T, Running), done, R).
api_restore_(T, Running) :-
    findall(run(C, P, T0),
            ( member([C, PT, T0], Running),
              ( text_term(PT, P) -> true ; throw(kb_error(bad_process(PT))) ) ),
            Runs),
    restore_situation(T, Runs).

% api_processes(-R): R = ok([[Component, [ProcessText, ...]], ...]).
api_processes(R) :-
    guarded(findall([C, Ts], ( running(C, Ps), maplist(term_text, Ps, Ts) ), L), L, R).

% request_action(+Name, +Args, +Time, -Action): start_P / end_P / P with P's text arguments.
request_action(Name, Args, T, A) :-
    (   atom_concat(start_, PName, Name) -> Phase = start
    ;   atom_concat(end_, PName, Name) -> Phase = end
    ;   PName = Name, Phase = start
    ),
    (   process_args(PName, Types) -> true ; throw(plan_failure(unknown_action(Name))) ),
    (   length(Types, L), length(Args, L) -> true
    ;   throw(plan_failure(bad_arguments(Name, Args)))
    ),
    maplist(typed_arg, Types, Args, Vals),
    P =.. [PName|Vals],
    process_def(_, P, SA, EA, T, T),
    ( Phase == start -> A = SA ; A = EA ).

typed_arg(node, A, V) :- arg_node(A, V).
typed_arg(number, A, V) :- arg_number(A, V).
typed_arg(direction, A, V) :- arg_word(A, V).
typed_arg(object, A, V) :- arg_name(A, V).

% api_query(+GoalText, +Max, -R): R = ok([SolutionText, ...]), "true" or "X = 1, Y = a" per
% solution (Max = 0: all); the goal cannot change the database.
api_query(Text, Max, R) :- guarded(api_query_(Text, Max, L), L, R).
api_query_(Text, Max, L) :-
    (   text_goal(Text, G, Bindings) -> true ; throw(plan_failure(syntax_error(Text))) ),
    (   callable(G) -> true ; throw(plan_failure(not_a_goal(Text))) ),
    (   integer(Max), Max >= 0 -> true ; throw(plan_failure(bad_max_solutions(Max))) ),
    solutions_upto(Max, Bindings, G, Sols),
    maplist(bindings_text, Sols, L).

bindings_text([], true) :- !.
bindings_text(Bs, T) :-
    findall(S, ( member(N = V, Bs), format_binding(N, V, S) ), Ss),
    join_texts(Ss, ', ', T).
format_binding(N, V, S) :- term_text(V, VT), join_texts([N, VT], ' = ', S).
