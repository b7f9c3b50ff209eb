% engine_swi.pl: everything specific to SWI-Prolog. The rest of eclipse/ uses only the predicates
% defined here plus ISO built-ins and the common list predicates (append/3, member/2, reverse/2,
% nth1/3, numlist/3, msort/2, keysort/2, foldl/4-6, maplist/2-4, exclude/3, partition/4,
% pairs_values/2, max_list/2, forall/2).
% A port to ECLiPSe rewrites this file (lib(lists), lib(apply), lib(m_map) or lib(hash), lib(heaps)).

:- use_module(library(lists)).
:- use_module(library(apply)).
:- use_module(library(pairs)).
:- use_module(library(assoc)).
:- use_module(library(heaps)).
:- use_module(library(solution_sequences)).

% Maps from ground keys to values (AVL trees).
map_new(M) :- empty_assoc(M).
map_get(M, K, V) :- get_assoc(K, M, V).
map_put(M0, K, V, M) :- put_assoc(K, M0, V, M).
map_pairs(M, Pairs) :- assoc_to_list(M, Pairs).

% Priority queues, smallest priority first.
pq_new(Q) :- empty_heap(Q).
pq_push(Q0, Priority, X, Q) :- add_to_heap(Q0, Priority, X, Q).
pq_pop(Q0, Priority, X, Q) :- get_from_heap(Q0, Priority, X, Q).

% Fixed-size arrays, 1-based, with backtrackable destructive update.
arr_new(N, V, A) :- functor(A, a, N), arr_fill(N, A, V).
arr_fill(0, _, _) :- !.
arr_fill(I, A, V) :- arg(I, A, V), I1 is I - 1, arr_fill(I1, A, V).
arr_get(I, A, V) :- arg(I, A, V).
arr_set(I, A, V) :- setarg(I, A, V).
arr_from_list(L, A) :- A =.. [a|L].
arr_to_list(A, L) :- A =.. [_|L].

% Text conversion. Text is an atom (or a string, as sent by clients).
term_text(T, Text) :- format(atom(Text), '~q', [T]).
number_text(N, Text) :- format(atom(Text), '~w', [N]).
join_texts(Parts, Sep, Text) :- atomic_list_concat(Parts, Sep, Text).
lower_text(A, L) :- downcase_atom(A, L).
% text_term(+Text, -Term): parse without running anything; fails on a syntax error.
text_term(Text, T) :- catch(term_to_atom(T, Text), _, fail).
% text_goal(+Text, -Goal, -Bindings): parse a goal keeping its variable names (Name=Var).
text_goal(Text, G, Bindings) :-
    catch(term_string(G, Text, [variable_names(Bindings)]), E, (print_message(silent, E), fail)).
% text_number(+Text, -N): a finite number written as text (or already a number).
text_number(N, N) :- number(N), !, finite(N).
text_number(Text, N) :-
    (atom(Text) ; string(Text)), !,
    normalize_space(string(S), Text),
    catch(number_string(N, S), _, fail),
    finite(N).
finite(N) :- number(N), N =:= N, abs(N) < 1.0e300.

% Goals run for clients: at most Max solutions (Max = 0: all), with database changes undone.
solutions_upto(0, Template, Goal, L) :- !, snapshot(findall(Template, Goal, L)).
solutions_upto(Max, Template, Goal, L) :- snapshot(findall(Template, limit(Max, Goal), L)).

% Global values that survive backtracking.
global_set(K, V) :- nb_setval(K, V).
global_get(K, V) :- nb_current(K, V).

% Wall-clock time in seconds (for measurements only, never in the model).
wall_time(T) :- get_time(T).
