/* An intrusive doubly linked list, as h2o's linklist: a node is a member
 * of the struct it links, an anchor (a node of its own) heads the list and
 * links to itself when the list is empty.  A node not in a list has NULL
 * links (a calloc'ed struct starts so), so unlinking it again is a no-op. */
#ifndef SRV_LIST_H
#define SRV_LIST_H

#include <stddef.h>

typedef struct srv_list {
    struct srv_list *prev, *next;
} srv_list;

/* The struct of type holding node as its member. */
#define SRV_LIST_ENTRY(node, type, member)                                    \
    ((type *)(void *)((char *)(node) - offsetof(type, member)))

static inline void srv_list_init(srv_list *anchor)
{
    anchor->prev = anchor->next = anchor;
}

static inline int srv_list_empty(const srv_list *anchor)
{
    return anchor->next == anchor;
}

/* Puts node, in no list, just before at. */
static inline void srv_list_insert(srv_list *at, srv_list *node)
{
    node->prev = at->prev;
    node->next = at;
    at->prev->next = node;
    at->prev = node;
}

static inline void srv_list_push_front(srv_list *anchor, srv_list *node)
{
    srv_list_insert(anchor->next, node);
}

static inline void srv_list_push_back(srv_list *anchor, srv_list *node)
{
    srv_list_insert(anchor, node);
}

static inline void srv_list_unlink(srv_list *node)
{
    if (!node->next)
        return;
    node->prev->next = node->next;
    node->next->prev = node->prev;
    node->prev = node->next = NULL;
}

#endif
