/* The Unbalance model's own state (see unbalance.c). */
#ifndef ROTORBEARING_UNBALANCE_H
#define ROTORBEARING_UNBALANCE_H

typedef struct {
    int initialized;
    double unbalance;       /* kg.m in effect: given, or from the balance grade */
} ModelData;

#endif
