/* SPDX-License-Identifier: MIT */
/* The other half of the deliberate call cycle (see ping.c). */
int cycle_sample_ping(int n);

int
cycle_sample_pong(int n)
{
    return n > 0 ? cycle_sample_ping(n - 1) : 1;
}
