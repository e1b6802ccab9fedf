# Which onset window carries range? Ridge regression of ln(range) on per-band
# log(onset PSD / clip PSD) of both ears, fit on train, R^2 on val (data/default).
import json, sys, numpy as np, scipy.io.wavfile as wf, scipy.signal as sg
d = sys.argv[1]
rows = [json.loads(l) for l in open(d + '/index.jsonl')]
rows.sort(key=lambda r: r['index'])
tr = [r for r in rows if r['split'] == 'train'][:2500]
va = [r for r in rows if r['split'] == 'val'][:800]
def onset(x):
    e = (x.astype(np.float64) ** 2).sum(1)
    run = np.convolve(e, np.ones(128), 'full')[:len(e)]
    th = run.max() * 10 ** (-3)
    first = int(np.argmax(run >= th))
    return max(first - 128, 0)
W = [256, 512, 1024, 2048, 4096, 8192]
def feats(r):
    fs, x = wf.read(d + '/' + r['wav'])
    x = x.astype(np.float64)
    if x.dtype != np.float64 or np.abs(x).max() > 2: pass
    o = onset(x)
    _, whole = sg.welch(x.T, fs)
    out = {}
    for w in W:
        s = max(o - 128, 0)
        seg = x[s:s + w]
        _, p = sg.welch(seg.T, fs, nperseg=256) if len(seg) >= 256 else (None, np.zeros_like(whole))
        ratio = np.log(p[:, :128] + 1e-20) - np.log(whole[:, :128] + 1e-20)
        out[w] = ratio.reshape(2, 16, 8).mean(2).ravel()
    lvl = np.log(whole[:, :128].mean(1) + 1e-20)
    return out, lvl
def build(rs):
    F = {w: [] for w in W}; L = []; y = []
    for r in rs:
        f, l = feats(r)
        for w in W: F[w].append(f[w])
        L.append(l)
        y.append(np.log(np.hypot(*r['egocentric_position'])))
    return {w: np.array(F[w]) for w in W}, np.array(L), np.array(y)
Ft, Lt, yt = build(tr); Fv, Lv, yv = build(va)
def ridge(X, y, Xv, yv, lam=1.0):
    mu, sd = X.mean(0), X.std(0) + 1e-9
    A = np.c_[(X - mu) / sd, np.ones(len(X))]
    B = np.c_[(Xv - mu) / sd, np.ones(len(Xv))]
    w = np.linalg.solve(A.T @ A + lam * np.eye(A.shape[1]), A.T @ y)
    pred = B @ w
    return 1 - ((pred - yv) ** 2).mean() / yv.var(), np.abs(np.exp(pred) - np.exp(yv)).mean()
print('val ln(range) variance %.3f, mean range %.2f m; guessing the mean range errs %.2f m' % (yv.var(), np.exp(yv).mean(), np.abs(np.exp(yt.mean()) - np.exp(yv)).mean()))
print('clip level only: R2 %.3f, range error %.2f m' % ridge(Lt, yt, Lv, yv))
for w in W:
    print('window %5d: R2 %.3f, range error %.2f m' % ((w,) + ridge(Ft[w], yt, Fv[w], yv)))
    print('  + clip level: R2 %.3f, range error %.2f m' % ridge(np.c_[Ft[w], Lt], yt, np.c_[Fv[w], Lv], yv))
allf = np.concatenate([Ft[w] for w in W], 1); allv = np.concatenate([Fv[w] for w in W], 1)
print('all windows: R2 %.3f, range error %.2f m' % ridge(allf, yt, allv, yv))
import itertools
for k in (2, 3):
    for combo in itertools.combinations(W, k):
        a = np.concatenate([Ft[w] for w in combo], 1); b = np.concatenate([Fv[w] for w in combo], 1)
        print(combo, 'R2 %.3f, range error %.2f m' % ridge(a, yt, b, yv))
