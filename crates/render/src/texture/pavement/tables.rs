//! Measured pavement layouts (docs/noise.md "Pavement"): generated from
//! POV-Ray 3.7 renders, one entry per `pattern`.

/// A periodic layout: `width` × `height` cells of the polygon's grid from
/// the origin, row by row; per cell one digit of bits that mark which of
/// its edges are tile edges (said per polygon below).
pub(super) struct Layout {
    pub width: usize,
    pub height: usize,
    pub edges: &'static [u8],
}

/// Squares, by `number_of_tiles` (1 to 6), then `pattern`: unit cells from
/// the origin, rows from z = 0 up; bit 1 marks a cell's low-x edge, bit 2
/// its low-z edge.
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

/// Triangles, by `number_of_tiles` (1 to 6), then `pattern`: cells of the
/// skewed grid `a = x − z/√3`, `b = 2z/√3`, each the triangle pointing
/// +z (`a + b < 1` in the cell) and the one above it; bit 1 marks the
/// +z triangle's low-a edge, bit 2 its low-b edge, bit 4 its third edge.
pub(super) const TRIANGLES: [&[Layout]; 6] = [
    &[Layout {
        width: 1,
        height: 1,
        edges: b"7",
    }],
    &[Layout {
        width: 1,
        height: 1,
        edges: b"6",
    }],
    &[Layout {
        width: 3,
        height: 3,
        edges: b"362236623",
    }],
    &[
        Layout {
            width: 2,
            height: 2,
            edges: b"6226",
        },
        Layout {
            width: 2,
            height: 2,
            edges: b"1661",
        },
        Layout {
            width: 2,
            height: 2,
            edges: b"3650",
        },
    ],
    &[
        Layout {
            width: 5,
            height: 5,
            edges: b"3262222326262232326262232",
        },
        Layout {
            width: 5,
            height: 5,
            edges: b"3212525321212535321212532",
        },
        Layout {
            width: 5,
            height: 5,
            edges: b"6216464621216464621616462",
        },
        Layout {
            width: 5,
            height: 5,
            edges: b"3253053032032532530330325",
        },
    ],
    &[
        Layout {
            width: 3,
            height: 1,
            edges: b"322",
        },
        Layout {
            width: 3,
            height: 1,
            edges: b"522",
        },
        Layout {
            width: 3,
            height: 3,
            edges: b"522252225",
        },
        Layout {
            width: 3,
            height: 6,
            edges: b"326250632025263502",
        },
        Layout {
            width: 3,
            height: 6,
            edges: b"323130332013233301",
        },
        Layout {
            width: 3,
            height: 6,
            edges: b"332121323211233112",
        },
        Layout {
            width: 2,
            height: 6,
            edges: b"326421234612",
        },
        Layout {
            width: 2,
            height: 6,
            edges: b"324603236430",
        },
        Layout {
            width: 3,
            height: 6,
            edges: b"362160236016623601",
        },
        Layout {
            width: 3,
            height: 1,
            edges: b"342",
        },
        Layout {
            width: 3,
            height: 3,
            edges: b"360036603",
        },
        Layout {
            width: 3,
            height: 3,
            edges: b"142214421",
        },
    ],
];

/// Hexagons, by `number_of_tiles` (1 to 5), then `pattern`: the hexagon
/// of circumradius 1 centred at (1, 0) + i·(3/2, √3/2) + j·(0, √3) is cell
/// (i, j); bit 1 marks its edge towards +j, bit 2 towards +i, bit 4
/// towards +i −j.
pub(super) const HEXAGONS: [&[Layout]; 5] = [
    &[
        Layout { width: 1, height: 1, edges: b"7" },
    ],
    &[
        Layout { width: 2, height: 1, edges: b"37" },
    ],
    &[
        Layout { width: 6, height: 3, edges: b"766667666776677666" },
        Layout { width: 6, height: 3, edges: b"364717173647471736" },
        Layout { width: 3, height: 1, edges: b"357" },
    ],
    &[
        Layout { width: 8, height: 4, edges: b"76666667666667766667766667766666" },
        Layout { width: 2, height: 2, edges: b"1374" },
        Layout { width: 4, height: 1, edges: b"5357" },
        Layout { width: 1, height: 4, edges: b"7726" },
        Layout { width: 2, height: 4, edges: b"32755677" },
        Layout { width: 2, height: 4, edges: b"76174726" },
        Layout { width: 2, height: 2, edges: b"7725" },
    ],
    &[
        Layout { width: 10, height: 5, edges: b"76666666676666666776666667766666677666666776666666" },
        Layout { width: 1, height: 5, edges: b"72667" },
        Layout { width: 10, height: 5, edges: b"36166667471666674736666747361667473616664736166667" },
        Layout { width: 10, height: 5, edges: b"76166747261667472676674726761647267616672676166747" },
        Layout { width: 1, height: 5, edges: b"72676" },
        Layout { width: 10, height: 5, edges: b"36072676070726760736267607360776073607260736072676" },
        Layout { width: 10, height: 5, edges: b"17460736064607360617073606174636061746070617460736" },
        Layout { width: 10, height: 10, edges: b"7621647733164773376277337621643762164773216477337647733762163376216477621647733764773376217337621647" },
        Layout { width: 10, height: 5, edges: b"55663356775677556633663356775577556633563356775566" },
        Layout { width: 2, height: 5, edges: b"3735267735" },
        Layout { width: 10, height: 5, edges: b"36350705760576363507350705763676363507050705763635" },
        Layout { width: 5, height: 5, edges: b"7634117634417633417663417" },
        Layout { width: 10, height: 5, edges: b"56572535777756572535357756572525357756575725357756" },
        Layout { width: 5, height: 5, edges: b"7655665567556765676567655" },
        Layout { width: 5, height: 5, edges: b"7665566557655765576657665" },
        Layout { width: 10, height: 5, edges: b"51645766736673516457645766735173516457665766735164" },
        Layout { width: 10, height: 5, edges: b"31633677643677643163643163367763367764317764316336" },
        Layout { width: 10, height: 5, edges: b"35667736653665356677667736653565356677367736653566" },
        Layout { width: 10, height: 5, edges: b"66752637757566752637377566752626377566757526377566" },
        Layout { width: 10, height: 5, edges: b"36156675471566754736667547361575473615664736156675" },
        Layout { width: 5, height: 5, edges: b"7656565657565766576557656" },
        Layout { width: 10, height: 5, edges: b"35267577667766352675267577663566352675777577663526" },
    ],
];
