# Words that name a catalog category without being an object's name or alias: synonyms and
# hypernyms (optgesture.front.catalog.lexicon). Each word maps to one category; plurals are derived.
ball: [sphere, orb, globe, balloon, marble]
box: [crate, carton, package, parcel, chest, present, gift, brick, cuboid]
pyramid: [tetrahedron]
can: [cylinder, tube, pipe, container, jar, canister, bucket, pot]
cone: [funnel, horn]
ring: [torus, wheel, tire, tyre, circle, loop, bracelet]
mug: [cup, teacup]
bottle: [flask, vase]
star: [starfish]
heart: [valentine]
