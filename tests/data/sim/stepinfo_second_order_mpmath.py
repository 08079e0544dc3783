# stepinfo of the closed loop of L = 1/(s (s + 1)): T = 1/(s^2 + s + 1), zeta = 1/2, wn = 1,
#   y(t) = 1 - exp(-t/2) (cos(wd t) + sin(wd t)/(2 wd)),  wd = sqrt(3)/2.
import mpmath as mp
mp.mp.dps = 30
wd = mp.sqrt(3)/2
y = lambda t: 1 - mp.exp(-t/2)*(mp.cos(wd*t) + mp.sin(wd*t)/(2*wd))
t10 = mp.findroot(lambda t: y(t)-mp.mpf('0.1'), 0.5)
t90 = mp.findroot(lambda t: y(t)-mp.mpf('0.9'), 1.7)
print('rise', mp.nstr(t90-t10, 20))
# settling: the last crossing of |y - 1| = 0.02 (look at every extremum's envelope)
ts = mp.findroot(lambda t: y(t)-mp.mpf('0.98'), 7.5)
print('cand 0.98', mp.nstr(ts,20), mp.nstr(y(ts),10))
ts2 = mp.findroot(lambda t: y(t)-mp.mpf('1.02'), 6.0)
print('cand 1.02', mp.nstr(ts2,20))
for k in range(1,6):
    tk = k*mp.pi/wd; print('extremum', k, mp.nstr(tk,15), mp.nstr(y(tk)-1,10))
print('overshoot_pct', mp.nstr(100*mp.exp(-mp.pi*0.5/mp.sqrt(1-mp.mpf(1)/4)),20))
print('peak_time', mp.nstr(mp.pi/wd,20))
