"""SIMD kernels of the Taylor solver: rows of ``nl`` lanes (points) held in LLVM vector registers.

:mod:`viscoimpact.model` integrates ``nl`` impacts in lockstep, one per lane, storing each
Taylor series as a C-contiguous ``(order + 1, nl)`` array whose row ``k`` holds coefficient
``k`` of every lane.  Numba's loop vectoriser leaves such short lane loops scalar (it unrolls
them fully, and numba keeps LLVM's SLP vectoriser off), so the arithmetic on whole rows is
emitted here directly as LLVM vector instructions through ``numba.extending.intrinsic``: a
row is one ``<nl x double>`` value, the Cauchy-product accumulators stay in registers.

Every lane performs exactly the same IEEE operations in the same order (``fma`` included),
whatever ``nl`` and whatever the other lanes hold, so a point's result does not depend on the
batch it is solved in.  ``nl`` must be a compile-time literal (``numba.literally``).
"""

from __future__ import annotations

from llvmlite import ir
from numba import types
from numba.core import cgutils
from numba.extending import intrinsic

_F64 = ir.DoubleType()
_I64 = ir.IntType(64)
_I32 = ir.IntType(32)

#: rows of the lane-parameter array ``S`` read by :func:`vtaylor` (see :mod:`viscoimpact.model`)
S_PH, S_PF, S_WA, S_WU, S_UE, S_T = range(6)


class _Rows:
    """Codegen helpers: load/store row ``i`` of array argument ``a``, splats, vector math."""

    def __init__(self, context, builder, sig, args, nl):
        self.c, self.b, self.sig, self.args, self.nl = context, builder, sig, args, nl
        self.vec = ir.VectorType(_F64, nl)
        self.ivec = ir.VectorType(_I64, nl)
        # data pointers up front, where they dominate every later use
        self.data = {i: context.make_array(t)(context, builder, args[i]).data
                     for i, t in enumerate(sig.args) if isinstance(t, types.Array)}

    def _ptr(self, a, row):
        if isinstance(row, int):
            row = ir.Constant(_I64, row)
        p = self.b.gep(self.data[a], [self.b.mul(row, ir.Constant(_I64, self.nl))])
        return self.b.bitcast(p, self.vec.as_pointer())

    def load(self, a, row):
        return self.b.load(self._ptr(a, row), align=8)

    def store(self, a, row, v):
        self.b.store(v, self._ptr(a, row), align=8)

    def splat(self, x):
        if not isinstance(x, ir.Value):
            return ir.Constant(self.vec, [float(x)] * self.nl)
        v = self.b.insert_element(ir.Constant(self.vec, None), x, ir.Constant(_I32, 0))
        mask = ir.Constant(ir.VectorType(_I32, self.nl), [0] * self.nl)
        return self.b.shuffle_vector(v, ir.Constant(self.vec, None), mask)

    def ivec_const(self, x):
        return ir.Constant(self.ivec, [x] * self.nl)

    def _call(self, name, *xs):
        fnty = ir.FunctionType(self.vec, [self.vec] * len(xs))
        fn = cgutils.get_or_insert_function(self.b.module, fnty, f"llvm.{name}.v{self.nl}f64")
        return self.b.call(fn, list(xs))

    def fma(self, a, x, y):
        return self._call("fma", a, x, y)

    def abs(self, x):
        return self._call("fabs", x)

    def max(self, x, y):
        return self._call("maxnum", x, y)

    def min(self, x, y):
        return self._call("minnum", x, y)

    def log2(self, x):
        """log2|x| to 3e-3 from the bit pattern: the exponent plus a quadratic in the mantissa.

        Finite for any input (0 gives -1023, inf and NaN about 1024), so no lane can poison
        the step size of the others."""
        b = self.b
        bits = b.bitcast(self.abs(x), self.ivec)
        e = b.sub(b.lshr(bits, self.ivec_const(52)), self.ivec_const(1023))
        mbits = b.or_(b.and_(bits, self.ivec_const((1 << 52) - 1)),
                      self.ivec_const(0x3FF0000000000000))
        m = b.fsub(b.bitcast(mbits, self.vec), self.splat(1.0))  # mantissa - 1, in [0, 1)
        # log2(1 + m) ~ m (c1 - c2 m), exact at m = 0 and 1
        q = self.fma(m, self.splat(-0.34484843), self.splat(1.34484843))
        return b.fadd(b.sitofp(e, self.vec), b.fmul(m, q))

    def exp2(self, y):
        """2**y to 1e-4 relative for |y| <= 1000: a cubic in the fraction, the integer part
        put into the exponent bits."""
        b = self.b
        fl = self._call("floor", y)
        f = b.fsub(y, fl)
        p = self.fma(f, self.splat(0.0790199), self.splat(0.2249341))
        p = self.fma(f, p, self.splat(0.6960461))
        p = self.fma(f, p, self.splat(1.0))
        e = b.shl(b.add(b.fptosi(fl, self.ivec), self.ivec_const(1023)), self.ivec_const(52))
        return b.fmul(p, b.bitcast(e, self.vec))


def _lane_kernel(emit, args: tuple):
    """The typing result of an intrinsic on rows of lanes: ``(signature, codegen)``, where
    codegen builds the body with ``emit(v, builder, llvm_args)`` (``v``: the :class:`_Rows`
    helpers); None unless the last argument, the lane count, is a literal."""
    nl = args[-1]
    if not isinstance(nl, types.IntegerLiteral):
        return None

    def codegen(context, builder, signature, llvm_args):
        emit(_Rows(context, builder, signature, llvm_args, nl.literal_value), builder, llvm_args)
        return context.get_dummy_value()

    return types.void(*args), codegen


@intrinsic(prefer_literal=True)
def vtaylor(typingctx, P, U, T, A, W, S, n, two, nl):
    """Taylor coefficients 1..n (in sigma/H) of the stage systems, all lanes at once.

    With row 0 of ``P`` (p) and ``U`` (u) set, fills rows 1..n of P, U, T (tau) and the
    auxiliary series ``A = p^2`` and ``W = wa A + wu U`` of the unified system (per lane ``S``
    rows ``ph, pf, wa, wu, ue, t``, set by :mod:`viscoimpact.model`)::

        P' = ph U + pf (A * P),   U' = ue (A * W),   T' = t P,

    each Cauchy product accumulated in two vector registers; ``A_k`` uses its symmetry (half
    the products).  ``A * P = p^3`` is formed only when ``two`` is nonzero (some lane in
    stage 2; ``pf = 0`` in stage 1).
    """
    def emit(v, b, args):
        iP, iU, iT, iA, iW, iS = range(6)
        n, two = args[6], args[7]
        ph, pf, wa, wu, ue, tt = (v.load(iS, r) for r in (S_PH, S_PF, S_WA, S_WU, S_UE, S_T))
        zero = ir.Constant(v.vec, None)
        one = ir.Constant(_I64, 1)
        izero = ir.Constant(_I64, 0)
        acc = [cgutils.alloca_once(b, v.vec) for _ in range(4)]
        with cgutils.for_range(b, n) as kl:
            k = kl.index
            k1 = b.add(k, one)
            rk = v.splat(b.fdiv(ir.Constant(_F64, 1.0), b.sitofp(k1, _F64)))
            # A_k = 2 sum_{j < (k+1)/2} P_j P_{k-j} (+ P_{k/2}^2 for even k)
            for a in acc[:2]:
                b.store(zero, a)
            half = b.ashr(k1, one)
            with cgutils.for_range(b, b.ashr(half, one)) as jl:
                j = b.shl(jl.index, one)
                for a, jj in ((acc[0], j), (acc[1], b.add(j, one))):
                    b.store(v.fma(v.load(iP, jj), v.load(iP, b.sub(k, jj)), b.load(a)), a)
            with b.if_then(b.icmp_signed("!=", b.and_(half, one), izero)):
                j = b.sub(half, one)
                b.store(v.fma(v.load(iP, j), v.load(iP, b.sub(k, j)), b.load(acc[0])), acc[0])
            b.store(b.fmul(b.fadd(b.load(acc[0]), b.load(acc[1])), v.splat(2.0)), acc[0])
            with b.if_then(b.icmp_signed("==", b.and_(k, one), izero)):
                pm = v.load(iP, b.ashr(k, one))
                b.store(v.fma(pm, pm, b.load(acc[0])), acc[0])
            ak = b.load(acc[0])
            v.store(iA, k, ak)
            uk = v.load(iU, k)
            v.store(iW, k, v.fma(wa, ak, b.fmul(wu, uk)))
            # (A * W)_k in acc[0], acc[1]; (A * P)_k in acc[2], acc[3]
            for a in acc:
                b.store(zero, a)
            pairs = b.ashr(k1, one)
            with b.if_else(b.icmp_signed("!=", two, ir.Constant(two.type, 0))) as (yes, no):
                with yes:
                    with cgutils.for_range(b, pairs) as jl:
                        j = b.shl(jl.index, one)
                        for par, jj in ((0, j), (1, b.add(j, one))):
                            aj = v.load(iA, jj)
                            kj = b.sub(k, jj)
                            b.store(v.fma(aj, v.load(iW, kj), b.load(acc[par])), acc[par])
                            b.store(v.fma(aj, v.load(iP, kj), b.load(acc[2 + par])),
                                    acc[2 + par])
                with no:
                    with cgutils.for_range(b, pairs) as jl:
                        j = b.shl(jl.index, one)
                        for par, jj in ((0, j), (1, b.add(j, one))):
                            kj = b.sub(k, jj)
                            b.store(v.fma(v.load(iA, jj), v.load(iW, kj), b.load(acc[par])),
                                    acc[par])
            with b.if_then(b.icmp_signed("==", b.and_(k1, one), one)):  # k even: term j = k
                b.store(v.fma(ak, v.load(iW, 0), b.load(acc[0])), acc[0])
                b.store(v.fma(ak, v.load(iP, 0), b.load(acc[2])), acc[2])
            e = b.fadd(b.load(acc[0]), b.load(acc[1]))
            f = b.fadd(b.load(acc[2]), b.load(acc[3]))
            v.store(iP, k1, b.fmul(rk, v.fma(pf, f, b.fmul(ph, uk))))
            v.store(iU, k1, b.fmul(rk, b.fmul(ue, e)))
            v.store(iT, k1, b.fmul(rk, b.fmul(tt, v.load(iP, k))))

    return _lane_kernel(emit, (P, U, T, A, W, S, n, two, nl))


@intrinsic(prefer_literal=True)
def vstep(typingctx, out, orow, P, U, n, shift, nl):
    """Jorba-Zou step of every lane, into row ``orow`` of ``out`` (units of the expansion H).

    ``h = 2**shift * rho``, ``rho = min_k (size/|c_k|)^(1/k)`` over the last five coefficients
    ``c_k`` of P and of U, each against that series' own size ``max_j |c_j| h^j`` (j <= n-5)
    over the step: first over h = 1 (the previous step), then once more over the h so found.
    Logarithms and powers are the bit-pattern approximations of :class:`_Rows` (h to ~1e-3,
    far inside the step rule's own safety margin); h is clamped to 2**[-1000, 1000].
    """
    def emit(v, b, args):
        orow, n, shift = args[1], args[4], args[5]
        tail = []
        for t in range(5):
            k = b.sub(n, ir.Constant(_I64, 4 - t))
            inv = v.splat(b.fdiv(ir.Constant(_F64, 1.0), b.sitofp(k, _F64)))
            tail.append((v.log2(v.load(2, k)), v.log2(v.load(3, k)), inv))
        k0 = b.sub(n, ir.Constant(_I64, 4))
        sp, su, wt = (cgutils.alloca_once(b, v.vec) for _ in range(3))
        h = v.splat(1.0)
        for weighted in (False, True):
            b.store(v.abs(v.load(2, 0)), sp)
            b.store(v.abs(v.load(3, 0)), su)
            b.store(v.splat(1.0), wt)
            with cgutils.for_range(b, k0, start=ir.Constant(_I64, 1)) as lp:
                ap, au = v.abs(v.load(2, lp.index)), v.abs(v.load(3, lp.index))
                if weighted:
                    ww = b.fmul(b.load(wt), h)
                    b.store(ww, wt)
                    ap, au = b.fmul(ap, ww), b.fmul(au, ww)
                b.store(v.max(b.load(sp), ap), sp)
                b.store(v.max(b.load(su), au), su)
            lsp, lsu = v.log2(b.load(sp)), v.log2(b.load(su))
            rho = v.splat(4096.0)
            for lp_, lu_, inv in tail:
                rp = b.fmul(b.fsub(lsp, lp_), inv)
                ru = b.fmul(b.fsub(lsu, lu_), inv)
                rho = v.min(rho, v.min(rp, ru))
            y = b.fadd(rho, v.splat(shift))
            h = v.exp2(v.max(v.min(y, v.splat(1000.0)), v.splat(-1000.0)))
        v.store(0, orow, h)

    return _lane_kernel(emit, (out, orow, P, U, n, shift, nl))


@intrinsic(prefer_literal=True)
def vhorner(typingctx, out, orow, C, n, hv, hrow, nl):
    """``out[orow] = sum_k C[k] h^k`` (k = 0..n) with each lane's own ``h = hv[hrow]``."""
    def emit(v, b, args):
        orow, n, hrow = args[1], args[3], args[5]
        h = v.load(4, hrow)
        acc = cgutils.alloca_once_value(b, v.load(2, n))
        with cgutils.for_range(b, n) as lp:
            k = b.sub(b.sub(n, lp.index), ir.Constant(_I64, 1))
            b.store(v.fma(b.load(acc), h, v.load(2, k)), acc)
        v.store(0, orow, b.load(acc))

    return _lane_kernel(emit, (out, orow, C, n, hv, hrow, nl))
