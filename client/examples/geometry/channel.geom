# A channel with a circular bump on its floor (arc, ref 1), an inlet, a spline ceiling (ref 3)
# and an outlet; an elliptic-ish obstacle as a closed spline (ref 5).
point a 0 0
point b 1 0
point m 1.5 0.25
point c 2 0
point d 3 0
point e 3 1
point f 0 1
point s1 2 1.1
point s2 1 0.9
segment a b 1
arc b m c 1
segment c d 1
segment d e 2
spline e s1 s2 f 3
segment f a 4
point o1 2.3 0.5
point o2 2.5 0.62
point o3 2.7 0.5
point o4 2.5 0.38
spline o1 o2 o3 o4 o1 5
