/* SPDX-License-Identifier: MIT */
/* Half of a deliberate call cycle (ping.c -> pong.c -> ping.c): the cycle check must fail on
 * these two objects, or it would pass on anything. */
int cycle_sample_pong(int n);

int
cycle_sample_ping(int n)
{
    return n > 0 ? cycle_sample_pong(n - 1) : 0;
}
