"""buffers.ArrayPool: an array is handed out again only once nothing refers to it."""

import numpy as np
import scipy.sparse as sp

from sphsim.buffers import KEEP, ArrayPool


def test_an_array_is_reused_only_after_its_last_holder_lets_go():
    pool = ArrayPool()
    n = 1000
    data, cols = pool.take("data", n, np.float64), pool.take("indices", n, np.int32)
    data[:] = 1.0
    cols[:] = np.arange(n)
    A = sp.csr_matrix((data, cols, np.arange(n + 1, dtype=np.int32)), shape=(n, n))
    where = data.ctypes.data  # the address: a name for the array itself would hold it
    del data, cols
    # the matrix holds views of both arrays: new requests get other memory
    again = pool.take("data", n, np.float64)
    assert not np.shares_memory(again, A.data)
    again[:] = 7.0
    assert np.all(A.data == 1.0)
    del again, A
    # nothing holds the first array now: it comes back, and a smaller request fits in it
    assert pool.take("data", n // 2, np.float64).ctypes.data == where


def test_names_keep_their_own_arrays_and_a_full_pool_stops_keeping():
    pool = ArrayPool()
    a = pool.take("indptr", 10, np.int32)
    b = pool.take("indices", 10, np.int32)
    assert not np.shares_memory(a, b)
    held = [pool.take("data", 100, np.float64) for _ in range(KEEP + 2)]
    assert len(pool.kept["data"]) == KEEP
    assert len({x.base.ctypes.data if x.base is not None else x.ctypes.data for x in held}) == KEEP + 2


def test_a_larger_request_replaces_a_free_array_that_is_too_small():
    pool = ArrayPool()
    small = pool.take("data", 100, np.float64)
    del small
    big = pool.take("data", 10_000, np.float64)
    assert big.size == 10_000 and len(pool.kept["data"]) == 1
    assert pool.kept["data"][0].size >= 10_000
