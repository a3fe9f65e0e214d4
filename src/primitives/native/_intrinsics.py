"""Compiled-code primitives of the native callback: pointers from addresses, calls of MuJoCo's C.

numba cannot call a C function given by an address, nor view memory at an address, by itself;
these intrinsics emit the few LLVM instructions that do. Imported only by a native run.
"""

from __future__ import annotations

import importlib
from typing import Any

import numpy as np

# numba's decorators confuse type checkers; everything below is typed by numba itself
numba: Any = importlib.import_module("numba")
_types: Any = numba.types
_cgutils: Any = importlib.import_module("numba.core.cgutils")
_intrinsic: Any = importlib.import_module("numba.extending").intrinsic
carray = numba.carray


@_intrinsic
def as_pointer(typingctx: Any, address: Any) -> Any:
    """``(void*) address``."""
    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.inttoptr(args[0], _cgutils.voidptr_t)
    return _types.voidptr(address), codegen


@_intrinsic
def as_address(typingctx: Any, pointer: Any) -> Any:
    """``(int64) pointer``."""
    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        return builder.ptrtoint(args[0], _cgutils.intp_t)
    return _types.int64(pointer), codegen


@_intrinsic
def call_jacobian(typingctx: Any, function: Any, m: Any, d: Any, jacp: Any, index: Any) -> Any:
    """``((void (*)(m, d, jacp, jacr, int)) function)(m, d, jacp, NULL, index)``."""
    from llvmlite import ir

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        vp = _cgutils.voidptr_t
        fnty = ir.FunctionType(ir.VoidType(), [vp, vp, vp, vp, ir.IntType(32)])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        idx = builder.trunc(args[4], ir.IntType(32))
        builder.call(fn, [args[1], args[2], args[3], _cgutils.get_null_value(vp), idx])
        return context.get_dummy_value()
    return _types.void(function, m, d, jacp, index), codegen


@_intrinsic
def call_stage(typingctx: Any, function: Any, m: Any, d: Any) -> Any:
    """``((void (*)(m, d)) function)(m, d)``: a MuJoCo stage such as ``mj_fwdPosition``."""
    from llvmlite import ir

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        vp = _cgutils.voidptr_t
        fnty = ir.FunctionType(ir.VoidType(), [vp, vp])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [args[1], args[2]])
        return context.get_dummy_value()
    return _types.void(function, m, d), codegen


@_intrinsic
def call_fullm(typingctx: Any, function: Any, m: Any, d: Any, dst: Any) -> Any:
    """``((void (*)(m, d, dst)) function)(m, d, dst)``: MuJoCo's ``mj_fullM``."""
    from llvmlite import ir

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        vp = _cgutils.voidptr_t
        fnty = ir.FunctionType(ir.VoidType(), [vp, vp, vp])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, [args[1], args[2], args[3]])
        return context.get_dummy_value()
    return _types.void(function, m, d, dst), codegen


@_intrinsic
def call_control(typingctx: Any, function: Any, m: Any, d: Any, a: Any, b: Any, c: Any,
                 e: Any, f: Any) -> Any:
    """``((void (*)(m, d, int64 x 5)) function)(m, d, a, b, c, e, f)``: the cached interpreter.

    The per-process callback calls the interpreter through its address, so compiling the
    callback compiles this call only, not the interpreter again.
    """
    from llvmlite import ir

    ints = (function, a, b, c, e, f)
    if not all(isinstance(x, _types.Integer) and x.bitwidth == 64 for x in ints) \
            or m != _types.voidptr or d != _types.voidptr:
        raise TypeError(f"call_control takes (int64, void*, void*, int64 x 5); got "
                        f"{(function, m, d, a, b, c, e, f)}")

    def codegen(context: Any, builder: Any, signature: Any, args: Any) -> Any:
        vp = _cgutils.voidptr_t
        i64 = ir.IntType(64)
        fnty = ir.FunctionType(ir.VoidType(), [vp, vp, i64, i64, i64, i64, i64])
        fn = builder.inttoptr(args[0], fnty.as_pointer())
        builder.call(fn, list(args[1:]))
        return context.get_dummy_value()
    return _types.void(function, m, d, a, b, c, e, f), codegen


@numba.njit(inline="always")
def f64(address: int, shape: Any) -> Any:
    """A float64 array over memory we own, at ``address``."""
    return carray(as_pointer(address), shape, dtype=np.float64)
