- a
,b
