# Closed-loop step response of hess-row6 at K_e = 0.77 (the built-in's nominal loop)
#   L(s) = G(s) e^{-sT}, G = (77 s + 385)/(s^4 + 19.14 s^3 + 1170.7 s^2 + 500 s), T = 0.5 s
# by the method of steps: Y(s) = sum_{k>=1} (-1)^(k+1) G^k e^{-k T s} / s, so
#   y(t) = sum_{k=1}^{floor(t/T)} (-1)^(k+1) g_k(t - k T),  g_k = inverse Laplace of G^k / s,
# each g_k (a rational function's, analytic for t > 0) by mpmath's de Hoog inversion at 40 digits.
import mpmath as mp
mp.mp.dps = 40
T = mp.mpf('0.5')
def G(s):
    return (77*s+385)/(s**4+mp.mpf('19.14')*s**3+mp.mpf('1170.7')*s**2+500*s)
def y(t):
    t = mp.mpf(t); total = mp.mpf(0); k = 1
    while k*T < t:
        total += (-1)**(k+1) * mp.invertlaplace(lambda s: G(s)**k/s, t-k*T, method='dehoog')
        k += 1
    return total
for t in ['0.75','1.3','2.0','3.7']:
    print(t, mp.nstr(y(t), 20))
