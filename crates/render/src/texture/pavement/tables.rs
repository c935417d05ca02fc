//! Measured pavement layouts (docs/noise.md "Pavement"): generated from
//! POV-Ray 3.7 renders, one entry per `pattern`.

/// A periodic layout of unit cells: `width` × `height` cells from the
/// origin, row by row from z = 0 up; per cell one digit, bit 1 set where
/// its low-x edge is a tile edge, bit 2 where its low-z edge is.
pub(super) struct Layout {
    pub width: usize,
    pub height: usize,
    pub edges: &'static [u8],
}

/// Squares, by `number_of_tiles` (1 to 6), then `pattern`.
pub(super) const SQUARES: [&[Layout]; 6] = [
    &[Layout { width: 1, height: 1, edges: b"3" }],
    &[
        Layout { width: 1, height: 2, edges: b"31" },
    ],
    &[
        Layout { width: 3, height: 1, edges: b"322" },
        Layout { width: 3, height: 2, edges: b"332121" },
    ],
    &[
        Layout { width: 4, height: 1, edges: b"3222" },
        Layout { width: 4, height: 2, edges: b"33221221" },
        Layout { width: 4, height: 2, edges: b"32212132" },
        Layout { width: 2, height: 2, edges: b"3210" },
        Layout { width: 2, height: 4, edges: b"23303203" },
    ],
    &[
        Layout { width: 5, height: 1, edges: b"32222" },
        Layout { width: 5, height: 2, edges: b"3322212221" },
        Layout { width: 5, height: 10, edges: b"23232300103223210300323220010322323030012322301030" },
        Layout { width: 5, height: 5, edges: b"3222122132132222221321322" },
        Layout { width: 5, height: 5, edges: b"3021321330330210213313302" },
        Layout { width: 10, height: 10, edges: b"3112232211112232211312232211312232211311232211311232211311222211311223211311223211311223221311223221" },
        Layout { width: 10, height: 10, edges: b"1312123212312123212112123212132123212131123212131223212131213212131212212131212312131212322131212321" },
        Layout { width: 10, height: 10, edges: b"3221313120131312032231203221310322131312213131203213120322132032213131221313120331312032211203221313" },
        Layout { width: 5, height: 5, edges: b"3122112213221312131213122" },
        Layout { width: 5, height: 10, edges: b"33021122132133013122302132213113302312210213321312" },
        Layout { width: 5, height: 10, edges: b"23223303203232203032232322030322323320303223203203" },
        Layout { width: 10, height: 5, edges: b"32230211313132230211113132230202113132232302113132" },
    ],
    &[
        Layout { width: 6, height: 1, edges: b"322222" },
        Layout { width: 6, height: 2, edges: b"322223132220" },
        Layout { width: 6, height: 2, edges: b"322223213220" },
        Layout { width: 6, height: 2, edges: b"322223221320" },
        Layout { width: 6, height: 6, edges: b"303222230322223032222303322230032223" },
        Layout { width: 6, height: 2, edges: b"322232103200" },
        Layout { width: 6, height: 2, edges: b"232322300210" },
        Layout { width: 6, height: 6, edges: b"320322232032223203322320032232203223" },
        Layout { width: 3, height: 2, edges: b"232300" },
        Layout { width: 3, height: 2, edges: b"322100" },
        Layout { width: 4, height: 3, edges: b"332212101021" },
        Layout { width: 6, height: 6, edges: b"322121221213212132121322213221132212" },
        Layout { width: 4, height: 3, edges: b"322231311202" },
        Layout { width: 3, height: 4, edges: b"322213112023" },
        Layout { width: 3, height: 6, edges: b"320310032031203103" },
        Layout { width: 6, height: 3, edges: b"330210021033103302" },
        Layout { width: 6, height: 12, edges: b"302231313202022313132023223130320231231302202313313022023132130223231320" },
        Layout { width: 6, height: 12, edges: b"313220122231132203222311322031223112220313231122203132311222031322112223" },
        Layout { width: 6, height: 6, edges: b"312211122113221131211312113122131221" },
        Layout { width: 6, height: 6, edges: b"132203313220031322203132220313322031" },
        Layout { width: 6, height: 6, edges: b"113222211322221132222113322211132221" },
        Layout { width: 4, height: 3, edges: b"322213312012" },
        Layout { width: 4, height: 3, edges: b"130212213131" },
        Layout { width: 6, height: 6, edges: b"323201312212013232123122320132221231" },
        Layout { width: 2, height: 3, edges: b"322112" },
        Layout { width: 2, height: 3, edges: b"321021" },
        Layout { width: 2, height: 3, edges: b"320312" },
        Layout { width: 6, height: 6, edges: b"312212122123221231212312123122231221" },
        Layout { width: 6, height: 6, edges: b"321312212032123213322120131232203221" },
        Layout { width: 6, height: 4, edges: b"231221302132221231132302" },
        Layout { width: 6, height: 4, edges: b"320231132203231320203132" },
        Layout { width: 6, height: 3, edges: b"313202023132320231" },
        Layout { width: 3, height: 4, edges: b"322321130122" },
        Layout { width: 12, height: 12, edges: b"302231313220132203022313223131322030220302231313313132203022030223131322313220302231022313132203322030223131231313220302203022313132131322030223" },
        Layout { width: 4, height: 6, edges: b"132012211331201321123113" },
    ],
];
