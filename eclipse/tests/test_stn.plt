% Simple temporal networks: Allen relations, consistency, bounds, the violated constraint.
:- begin_tests(stn).

% Two activities a = points 1, 2 and b = points 3, 4, durations [Lo, Hi].
two(ADur, BDur, Rel, Groups) :-
    A = i(1, 2), B = i(3, 4),
    ADur = Al-Ah, BDur = Bl-Bh,
    duration_edges(A, Al, Ah, Da), duration_edges(B, Bl, Bh, Db),
    findall(E, ( member(P, [1, 2, 3, 4]), not_before(P, 0, E) ), O),
    R =.. [Rel, A, B], allen(R, Er),
    Groups = [g(origin, O), g(duration(a), Da), g(duration(b), Db), g(Rel, Er)].

test(before_bounds) :-
    two(2-4, 3-5, before, G), stn_solve(5, G, bounds(Est, Lst)),
    arr_get(4, Est, SB), SB =:= 2,      % b starts once a has run its 2 s
    arr_get(5, Est, EB), EB =:= 5,
    arr_get(4, Lst, inf).
test(meets_and_deadline) :-
    two(2-4, 3-5, meets, G0), not_after(4, 6, D), append(G0, [g(deadline(6), [D])], G),
    stn_solve(5, G, bounds(_, Lst)),
    arr_get(3, Lst, LEA), LEA =:= 3.      % a must end by 6 - 3
test(during_consistent) :-
    two(2-3, 5-10, during, G), stn_solve(5, G, bounds(_, _)).
test(during_too_long, [R == inconsistent(during)]) :-
    two(6-8, 2-5, during, G), stn_solve(5, G, R).
test(equals_needs_overlapping_durations, [R == inconsistent(equals)]) :-
    two(1-2, 3-4, equals, G), stn_solve(5, G, R).
test(starts_and_finishes) :-
    two(1-2, 3-4, starts, G1), stn_solve(5, G1, bounds(_, _)),
    two(1-2, 3-4, finishes, G2), stn_solve(5, G2, bounds(Est, _)),
    arr_get(2, Est, SA), SA =:= 1.        % a starts 1 s (at least) after b
test(overlaps, [R == inconsistent(before(b, a))]) :-
    two(2-4, 2-4, overlaps, G), stn_solve(5, G, bounds(_, _)),
    allen(before(i(3, 4), i(1, 2)), E), append(G, [g(before(b, a), E)], G2),
    stn_solve(5, G2, R).
test(cycle_names_first_violated_group, [R == inconsistent(before(b, a))]) :-
    A = i(1, 2), B = i(3, 4),
    duration_edges(A, 1, 2, Da), duration_edges(B, 1, 2, Db),
    allen(before(A, B), E1), allen(before(B, A), E2),
    stn_solve(5, [g(duration(a), Da), g(duration(b), Db), g(before(a, b), E1), g(before(b, a), E2),
                  g(later, [e(0, 1, 100)])], R).
test(inverse_relations) :-
    allen(after(i(1, 2), i(3, 4)), E1), allen(before(i(3, 4), i(1, 2)), E1),
    allen(contains(i(1, 2), i(3, 4)), E2), allen(during(i(3, 4), i(1, 2)), E2).

% Bellman-Ford agrees with Floyd-Warshall on random networks.
random_net(N, M, Es) :-
    N1 is N - 1,
    findall(e(U, V, W), ( between(1, M, _), random_between(0, N1, U), random_between(0, N1, V),
                          U =\= V, random_between(-3, 10, W) ), Es0),
    findall(e(P, 0, 0), between(1, N1, P), Back),   % every point after the origin
    append(Back, Es0, Es).
test(bellman_ford_matches_floyd_warshall) :-
    set_random(seed(7)),
    forall(between(1, 60, _),
           ( random_between(3, 8, N), random_between(2, 16, M), random_net(N, M, Es),
             (   stn_minimal(N, Es, Mat)
             ->  stn_solve(N, [g(all, Es)], bounds(Est, Lst)),
                 forall(between(1, N, I),
                        ( arr_get(I, Mat, Row), arr_get(1, Row, DX0), arr_get(I, Est, E),
                          ( DX0 == inf -> E =:= 0 ; abs(-DX0 - E) < 1.0e-9 ),
                          arr_get(1, Mat, Row0), arr_get(I, Row0, D0X), arr_get(I, Lst, L),
                          ( D0X == inf -> L == inf ; abs(D0X - L) < 1.0e-9 ) ))
             ;   stn_solve(N, [g(all, Es)], inconsistent(all))
             ) )).

:- end_tests(stn).
