#!/usr/bin/env python3
# Independent ChaCha8 (RFC 8439 quarter round, 8 rounds, 64-bit counter + 64-bit stream)
# seeded as rand_core's seed_from_u64 (PCG32 expansion), to check the values pinned by the
# test of crates/phs-core/src/rng.rs.
M = 0xffffffff
def rotl(x, n): return ((x << n) | (x >> (32 - n))) & M
def qr(s, a, b, c, d):
    s[a] = (s[a] + s[b]) & M; s[d] = rotl(s[d] ^ s[a], 16)
    s[c] = (s[c] + s[d]) & M; s[b] = rotl(s[b] ^ s[c], 12)
    s[a] = (s[a] + s[b]) & M; s[d] = rotl(s[d] ^ s[a], 8)
    s[c] = (s[c] + s[d]) & M; s[b] = rotl(s[b] ^ s[c], 7)
def block(key, ctr, stream, rounds=8):
    st = [0x61707865, 0x3320646e, 0x79622d32, 0x6b206574] + key + [ctr & M, ctr >> 32, stream & M, stream >> 32]
    w = st[:]
    for _ in range(rounds // 2):
        qr(w,0,4,8,12); qr(w,1,5,9,13); qr(w,2,6,10,14); qr(w,3,7,11,15)
        qr(w,0,5,10,15); qr(w,1,6,11,12); qr(w,2,7,8,13); qr(w,3,4,9,14)
    return [(w[i] + st[i]) & M for i in range(16)]
def seed_from_u64(state):
    MUL, INC = 0x5851F42D4C957F2D, 0xA17654E46FBE17F3
    out = b""
    for _ in range(8):
        state = (state * MUL + INC) & 0xffffffffffffffff
        xs = (((state >> 18) ^ state) >> 27) & M
        rot = state >> 59
        x = ((xs >> rot) | (xs << (32 - rot))) & M
        out += x.to_bytes(4, "little")
    return [int.from_bytes(out[4*i:4*i+4], "little") for i in range(8)]
def u64s(seed, stream, n):
    key = seed_from_u64(seed); words = []; ctr = 0
    while len(words) < 2 * n:
        words += block(key, ctr, stream); ctr += 1
    return [words[2*i] | (words[2*i+1] << 32) for i in range(n)]
a = u64s(0, 0, 2); b = u64s(0, 1, 1)
print(" ".join("%#018x" % v for v in a + b))
