# stepinfo of hess-row6 closed at K_e = 0.77 (steady state 1), from the method-of-steps series
#   y(t) = sum_{k=1}^{floor(t/T)} (-1)^(k+1) g_k(t - kT), g_k = L^-1[G^k / s], and
#   y'(t) = sum_k (-1)^(k+1) h_k(t - kT),  h_k = L^-1[G^k],
# each term by mpmath's de Hoog inversion at 40 digits; roots by mpmath.findroot (secant) from
# locus's value (the peak: y' = 0). Output: peak_time_s 6.026938506677672 peak 1.401341946295236
import mpmath as mp
mp.mp.dps = 40
T = mp.mpf('0.5')
G = lambda s: (77*s+385)/(s**4+mp.mpf('19.14')*s**3+mp.mpf('1170.7')*s**2+500*s)
def series(t, extra):
    t = mp.mpf(t); total = mp.mpf(0); k = 1
    while k*T < t:
        total += (-1)**(k+1) * mp.invertlaplace(lambda s: G(s)**k * s**extra, t-k*T, method='dehoog')
        k += 1
    return total
y = lambda t: series(t, -1)
dy = lambda t: series(t, 0)
tp = mp.findroot(dy, mp.mpf('6.02693850668'))
print('peak_time_s', mp.nstr(tp, 16), 'peak', mp.nstr(y(tp), 16))
